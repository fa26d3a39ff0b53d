//! Deep SORT detection files (`.npy`).
