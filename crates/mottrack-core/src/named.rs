//! Enums that users choose by name (flags, config values): one list of (value, name) per
//! enum, so that every front end (the command line, Python) reads and prints the same names.

/// An enum with a fixed name per value.
pub trait Named: Copy + PartialEq + 'static {
    /// Every value with its name, in the order users see them listed.
    const NAMES: &'static [(Self, &'static str)];

    /// The name of `self`.
    fn name(self) -> &'static str {
        Self::NAMES.iter().find(|(value, _)| *value == self).map_or("", |(_, name)| name)
    }

    /// The value named `name` (ASCII case ignored).
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().find(|(_, known)| known.eq_ignore_ascii_case(name)).map(|(value, _)| *value)
    }
}

#[cfg(test)]
mod tests {
    use super::Named;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Colour {
        Red,
        DarkBlue,
    }

    impl Named for Colour {
        const NAMES: &'static [(Self, &'static str)] = &[(Colour::Red, "red"), (Colour::DarkBlue, "dark-blue")];
    }

    #[test]
    fn names_round_trip_and_ignore_case() {
        assert_eq!(Colour::DarkBlue.name(), "dark-blue");
        assert_eq!(Colour::from_name("DARK-blue"), Some(Colour::DarkBlue));
        assert_eq!(Colour::from_name("green"), None);
        assert_eq!(Colour::from_name(Colour::Red.name()), Some(Colour::Red));
    }
}
