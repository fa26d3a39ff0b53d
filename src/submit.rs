//! Submission zips for the MOTChallenge server.
