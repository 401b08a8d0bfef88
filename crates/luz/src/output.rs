//! `--format`: the output format of the commands.

use clap::ValueEnum;

/// What a command prints on stdout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// For a person: lines or a table; errors drawn on stderr.
    Human,
    /// JSON objects, one a line (each command's documentation lists them).
    Json,
    /// A SARIF 2.1.0 log (validate only).
    Sarif,
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let value = self.to_possible_value().expect("no format is skipped");
        f.write_str(value.get_name())
    }
}

/// The parser of a command that prints `human` or `json` only.
#[cfg(feature = "gpu")]
pub fn human_or_json() -> impl clap::builder::TypedValueParser<Value = Format> {
    use clap::builder::{PossibleValuesParser, TypedValueParser};
    let values = [Format::Human, Format::Json].map(|f| f.to_possible_value().expect("not skipped"));
    PossibleValuesParser::new(values)
        .map(|name| Format::from_str(&name, false).expect("one of the possible values"))
}
