"""Drop-in layers for other tools' Python APIs, computed by mottrack:
:mod:`mottrack.compat.trackeval` (TrackEval's MOTChallenge evaluation)."""
