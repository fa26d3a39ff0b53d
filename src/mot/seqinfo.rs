//! `seqinfo.ini`: the sequence name, length, frame rate and image size of a
//! MOTChallenge sequence.

use crate::error::InputError;
use std::path::Path;

/// The longest sequence accepted (MOTChallenge sequences have at most a few thousand frames).
pub const MAX_LENGTH: u32 = 1_000_000;

/// The `[Sequence]` section of a `seqinfo.ini`.
#[derive(Debug, Clone, PartialEq)]
pub struct SeqInfo {
    /// `name=`.
    pub name: String,
    /// `seqLength=`: frames are numbered 1..=length.
    pub length: u32,
    /// `frameRate=` (0 when absent).
    pub frame_rate: f64,
    /// `imWidth=` (0 when absent).
    pub image_width: u32,
    /// `imHeight=` (0 when absent).
    pub image_height: u32,
}

impl SeqInfo {
    /// Reads `<sequence_dir>/seqinfo.ini`.
    pub fn read(sequence_dir: &Path) -> Result<Self, InputError> {
        let path = sequence_dir.join("seqinfo.ini");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| InputError::file(&path, format!("cannot read seqinfo.ini: {e}")))?;
        Self::parse(&path, &text)
    }

    /// Parses the text of a `seqinfo.ini` (keys are case-insensitive, as configparser's).
    pub fn parse(path: &Path, text: &str) -> Result<Self, InputError> {
        let mut in_sequence = false;
        let mut name = None;
        let mut length = None;
        let mut frame_rate = 0.0;
        let mut image_width = 0;
        let mut image_height = 0;
        for (index, raw) in text.lines().enumerate() {
            let line_number = index + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with(';') {
                continue;
            }
            if line.starts_with('[') {
                in_sequence = line.eq_ignore_ascii_case("[sequence]");
                continue;
            }
            if !in_sequence {
                continue;
            }
            let Some((key, value)) = line.split_once(['=', ':']) else {
                return Err(InputError::line(path, line_number, format!("expected key=value, found {line:?}")));
            };
            let key = key.trim().to_ascii_lowercase();
            let value = value.trim();
            let number = |what: &str| -> Result<u32, InputError> {
                value.parse::<u32>().map_err(|_| {
                    InputError::line(
                        path,
                        line_number,
                        format!("{what} must be a non-negative integer, found {value:?}"),
                    )
                })
            };
            match key.as_str() {
                "name" => name = Some(value.to_string()),
                "seqlength" => length = Some(number("seqLength")?),
                "imwidth" => image_width = number("imWidth")?,
                "imheight" => image_height = number("imHeight")?,
                "framerate" => {
                    frame_rate = value.parse::<f64>().map_err(|_| {
                        InputError::line(path, line_number, format!("frameRate must be a number, found {value:?}"))
                    })?
                }
                _ => {}
            }
        }
        let length = length.ok_or_else(|| InputError::file(path, "no seqLength in the [Sequence] section"))?;
        if length > MAX_LENGTH {
            return Err(InputError::file(path, format!("seqLength {length} is larger than {MAX_LENGTH} frames")));
        }
        let name = match name {
            Some(name) => name,
            None => path
                .parent()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .ok_or_else(|| InputError::file(path, "no name in the [Sequence] section"))?,
        };
        Ok(Self { name, length, frame_rate, image_width, image_height })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_motchallenge_file() {
        let text = "[Sequence]\nname=MOT16-02\nimDir=img1\nframeRate=30\nseqLength=600\nimWidth=1920\nimHeight=1080\nimExt=.jpg\n";
        let info = SeqInfo::parse(Path::new("x/seqinfo.ini"), text).unwrap();
        assert_eq!(
            info,
            SeqInfo { name: "MOT16-02".into(), length: 600, frame_rate: 30.0, image_width: 1920, image_height: 1080 }
        );
    }

    #[test]
    fn missing_length_is_an_error() {
        let error = SeqInfo::parse(Path::new("s/seqinfo.ini"), "[Sequence]\nname=A\n").unwrap_err();
        assert_eq!(error.to_string(), "s/seqinfo.ini: no seqLength in the [Sequence] section");
        let error = SeqInfo::parse(Path::new("s/seqinfo.ini"), "[Sequence]\nseqLength=ten\n").unwrap_err();
        assert!(error.to_string().starts_with("s/seqinfo.ini:2: seqLength"));
        let error = SeqInfo::parse(Path::new("s/seqinfo.ini"), "[Sequence]\nseqLength=4000000000\n").unwrap_err();
        assert_eq!(error.to_string(), "s/seqinfo.ini: seqLength 4000000000 is larger than 1000000 frames");
    }
}
