//! `seqinfo.ini`: the sequence name, length, frame rate and image size of a
//! MOTChallenge sequence.

use crate::mot::text;
use mottrack_core::error::{InputError, quote_str};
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
        Self::read_file(&sequence_dir.join("seqinfo.ini"))
    }

    /// Reads a `seqinfo.ini` file of any name.
    pub fn read_file(path: &Path) -> Result<Self, InputError> {
        let text = text::read_string(path, |e| format!("cannot read seqinfo.ini: {e}"))?;
        Self::parse(path, &text)
    }

    /// Parses the text of a `seqinfo.ini` as Python's `configparser` (what TrackEval reads
    /// it with) does: section names are case-sensitive (`[sequence]` is not `[Sequence]`),
    /// option names are not; a duplicate section or option, an option before the first
    /// section or a line without `=` or `:` is an error; an indented line continues the
    /// value above it; `[DEFAULT]` values are defaults of every section. Unlike
    /// configparser, a leading UTF-8 byte-order mark is skipped.
    pub fn parse(path: &Path, text: &str) -> Result<Self, InputError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.as_bytes().contains(&0) {
            text::check(path, text.as_bytes())?;
        }
        let ini = Ini::parse(path, text)?;
        let Some(section) = ini.sections.iter().position(|(name, _)| name == "Sequence") else {
            let near = ini.sections.iter().find(|(name, _)| name.trim().eq_ignore_ascii_case("sequence"));
            return Err(InputError::file(
                path,
                match near {
                    Some((name, _)) => format!(
                        "no [Sequence] section (section names are case-sensitive, as in TrackEval's configparser; found [{}])",
                        quote_str(name).trim_matches('"')
                    ),
                    None => "no [Sequence] section".to_string(),
                },
            ));
        };
        let get = |key: &str| ini.get(section, key);
        let number = |what: &str, (line, value): (usize, &str)| -> Result<u32, InputError> {
            python_int(value).ok_or_else(|| {
                InputError::line(
                    path,
                    line,
                    format!("{what} must be a non-negative integer, found {}", quote_str(value)),
                )
            })
        };
        let length = match get("seqlength") {
            Some(entry) => number("seqLength", entry)?,
            None => return Err(InputError::file(path, "no seqLength in the [Sequence] section")),
        };
        let image_width = get("imwidth").map(|entry| number("imWidth", entry)).transpose()?.unwrap_or(0);
        let image_height = get("imheight").map(|entry| number("imHeight", entry)).transpose()?.unwrap_or(0);
        let frame_rate = match get("framerate") {
            Some((line, value)) => value.trim().parse::<f64>().map_err(|_| {
                InputError::line(path, line, format!("frameRate must be a number, found {}", quote_str(value)))
            })?,
            None => 0.0,
        };
        if length > MAX_LENGTH {
            return Err(InputError::file(path, format!("seqLength {length} is larger than {MAX_LENGTH} frames")));
        }
        let name = match get("name") {
            Some((line, name)) if mottrack_core::names::has_control(name) => {
                return Err(InputError::line(
                    path,
                    line,
                    format!("name {} holds a control character (NUL, escape, ...)", quote_str(name)),
                ));
            }
            Some((_, name)) => name.to_string(),
            None => path
                .parent()
                .and_then(|p| p.file_name())
                .map(|n| n.to_string_lossy().into_owned())
                .ok_or_else(|| InputError::file(path, "no name in the [Sequence] section"))?,
        };
        Ok(Self { name, length, frame_rate, image_width, image_height })
    }
}

/// Python's `int(text)` for non-negative values that fit a `u32`: surrounding whitespace,
/// a `+` sign, leading zeros and single underscores between digits are allowed.
fn python_int(text: &str) -> Option<u32> {
    let text = text.trim();
    let digits = text.strip_prefix('+').unwrap_or(text);
    if digits.is_empty() || digits.starts_with('_') || digits.ends_with('_') || digits.contains("__") {
        return None;
    }
    if !digits.bytes().all(|b| b.is_ascii_digit() || b == b'_') {
        return None;
    }
    digits.replace('_', "").parse::<u32>().ok()
}

/// The sections of an ini file in file order: (name, options (lower-cased name, 1-based line,
/// value)); the `DEFAULT` section's options are kept apart.
struct Ini {
    sections: Vec<(String, Vec<IniOption>)>,
    defaults: Vec<IniOption>,
}

/// One option of an ini section: (lower-cased name, 1-based line, value).
type IniOption = (String, usize, String);

impl Ini {
    /// The value of option `key` (lower case) in section `index`, or its `[DEFAULT]` value.
    fn get(&self, index: usize, key: &str) -> Option<(usize, &str)> {
        fn find<'a>(options: &'a [IniOption], key: &str) -> Option<(usize, &'a str)> {
            options.iter().find(|(name, _, _)| name == key).map(|(_, line, value)| (*line, value.as_str()))
        }
        find(&self.sections[index].1, key).or_else(|| find(&self.defaults, key))
    }

    /// The options of section `index` (`None`: `[DEFAULT]`).
    fn options(&mut self, index: Option<usize>) -> &mut Vec<IniOption> {
        match index {
            Some(section) => &mut self.sections[section].1,
            None => &mut self.defaults,
        }
    }

    /// configparser's `read_string` with its default settings (see [`SeqInfo::parse`]).
    fn parse(path: &Path, text: &str) -> Result<Self, InputError> {
        let mut ini = Ini { sections: Vec::new(), defaults: Vec::new() };
        // None: before the first section; Some(None): DEFAULT; Some(Some(i)): section i.
        let mut current: Option<Option<usize>> = None;
        // The indent of the last option line, while its value may continue.
        let mut option_indent: Option<usize> = None;
        for (index, raw) in text.lines().enumerate() {
            let line_number = index + 1;
            if raw.len() > text::MAX_LINE_BYTES {
                return Err(InputError::line(
                    path,
                    line_number,
                    format!("line longer than {} bytes (1 MiB)", text::MAX_LINE_BYTES),
                ));
            }
            let line = raw.trim();
            if line.starts_with('#') || line.starts_with(';') {
                continue;
            }
            let indent = raw.len() - raw.trim_start().len();
            if line.is_empty() {
                // configparser keeps empty lines inside a value; they matter only if an
                // indented line follows, which then continues it.
                continue;
            }
            if let (Some(section), Some(option_indent)) = (current, option_indent)
                && indent > option_indent
            {
                if let Some(last) = ini.options(section).last_mut() {
                    last.2.push('\n');
                    last.2.push_str(line);
                }
                continue;
            }
            if let Some(rest) = line.strip_prefix('[')
                && let Some(end) = rest.rfind(']')
                && end > 0
            {
                let name = &rest[..end];
                option_indent = None;
                if name == "DEFAULT" {
                    current = Some(None);
                    continue;
                }
                if ini.sections.iter().any(|(existing, _)| existing == name) {
                    return Err(InputError::line(
                        path,
                        line_number,
                        format!("section [{}] appears twice (configparser: DuplicateSectionError)", name),
                    ));
                }
                ini.sections.push((name.to_string(), Vec::new()));
                current = Some(Some(ini.sections.len() - 1));
                continue;
            }
            let Some(section) = current else {
                return Err(InputError::line(
                    path,
                    line_number,
                    format!(
                        "expected a section header such as [Sequence] first, found {} (configparser: MissingSectionHeaderError)",
                        quote_str(line)
                    ),
                ));
            };
            let Some(split) = line.find(['=', ':']) else {
                return Err(InputError::line(
                    path,
                    line_number,
                    format!("expected key=value, found {}", quote_str(line)),
                ));
            };
            let key = line[..split].trim().to_lowercase();
            if key.is_empty() {
                return Err(InputError::line(
                    path,
                    line_number,
                    format!("expected key=value, found {}", quote_str(line)),
                ));
            }
            let value = line[split + 1..].trim().to_string();
            let options = ini.options(section);
            if let Some((_, first, _)) = options.iter().find(|(name, _, _)| *name == key) {
                return Err(InputError::line(
                    path,
                    line_number,
                    format!(
                        "option {} appears twice in its section (first on line {first}; configparser: DuplicateOptionError)",
                        quote_str(&key)
                    ),
                ));
            }
            options.push((key, line_number, value));
            option_indent = Some(indent);
        }
        Ok(ini)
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
