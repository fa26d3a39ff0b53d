//! Association stages of the trackers, one file per stage, and their cost terms.

pub mod box_costs;
pub mod byte;
pub mod lap;
pub mod ocr;
pub mod sort_iou;
