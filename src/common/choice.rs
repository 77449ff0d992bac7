//! Choices: the enums a study key selects by name (`material.kernel = "conical"`). One list per
//! enum ([`choices!`]) gives its names, its values and the conversions both ways, so a name
//! and its variant cannot drift apart and matching on the variant is exhaustive.

/// An enum whose values a study file names by word.
pub trait Choice: Copy + PartialEq + 'static {
    /// The names, in the order of [`Choice::ALL`].
    const NAMES: &'static [&'static str];
    /// Every value, in the order of [`Choice::NAMES`].
    const ALL: &'static [Self];

    /// The value of that name.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }

    /// Its name in study files, tables and reports.
    fn name(self) -> &'static str {
        let i = Self::ALL.iter().position(|v| *v == self);
        // Every value is listed: `choices!` builds both lists from one.
        i.map_or("?", |i| Self::NAMES[i])
    }
}

/// Implements [`Choice`] for a field-less enum from one list of `Variant = "name"` pairs.
#[macro_export]
macro_rules! choices {
    ($ty:ty { $($variant:ident = $name:literal),+ $(,)? }) => {
        impl $crate::common::Choice for $ty {
            const NAMES: &'static [&'static str] = &[$($name),+];
            const ALL: &'static [Self] = &[$(<$ty>::$variant),+];
        }
    };
}

#[cfg(test)]
mod tests {
    use super::Choice;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Shape {
        Round,
        Flat,
    }
    choices!(Shape {
        Round = "round",
        Flat = "flat"
    });

    #[test]
    fn names_and_values_convert_both_ways() {
        assert_eq!(Shape::from_name("flat"), Some(Shape::Flat));
        assert_eq!(Shape::from_name("square"), None);
        assert_eq!(Shape::Round.name(), "round");
        assert_eq!(Shape::NAMES, ["round", "flat"]);
    }
}
