//! The TrackEval-exact MOTChallenge evaluator.
