//! The detector's knobs as `detect` flags, one per row of the library's
//! knob table ([`optcorner::knobs::KNOBS`]): its name with dashes, its doc
//! line, range and defaults in `--help`. `--preset` picks the base
//! configuration, `--config FILE.json` overrides some of it, every explicit
//! flag overrides one knob, and the library checks the result.

use std::path::PathBuf;

use clap::{value_parser, Arg, ArgMatches, Command, ValueEnum};
use optcorner::knobs::{self, Knob, KNOBS};
use optcorner::{DetectorConfig, Error, KnobValue};

pub use optcorner::corner_record::Parameters;

/// `--preset`, `--config` and one flag per knob, in the table's order.
#[derive(Debug, Clone, Default)]
pub struct ParamArgs {
    pub preset: Preset,
    pub config_file: Option<PathBuf>,
    /// The knobs given as flags, as their flags' parsers read them.
    pub knobs: Vec<(&'static str, KnobValue)>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// The project's tuned configuration.
    #[default]
    Default,
    /// The paper's literal method (raw masks, no NMS, no border margin).
    Paper,
}

impl Preset {
    fn config(self) -> DetectorConfig {
        match self {
            Preset::Default => DetectorConfig::default(),
            Preset::Paper => DetectorConfig::paper(),
        }
    }
}

/// A knob's flag: its doc line and range, then its default and the paper
/// preset's where that differs, read from the library.
fn knob_arg(knob: &'static Knob) -> Arg {
    let (default, paper) = (
        knob.show(&DetectorConfig::default()),
        knob.show(&DetectorConfig::paper()),
    );
    let defaults = if default == paper {
        format!("[default: {default}]")
    } else {
        format!("[default: {default}; with --preset paper: {paper}]")
    };
    let unset = knob.unset.map_or(String::new(), |u| format!(", or {u}"));
    let unit = if knob.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", knob.unit)
    };
    Arg::new(knob.name)
        .long(knob.flag())
        .visible_aliases(knob.aliases.iter().copied())
        .value_name(knob.value_name)
        .help(format!(
            "{} Takes {}{unset}{unit}. {defaults}",
            knob.doc, knob.kind
        ))
        .help_heading("Detector")
        // `--threshold-absolute -1` is a value, and `--canny-low -1` meets
        // the knob's own range message, not clap's "unexpected argument".
        .allow_negative_numbers(true)
        .value_parser(move |text: &str| match knob.parse(text) {
            Ok(value) => Ok(value),
            Err(Error::Config { reason, .. }) => Err(reason),
            Err(e) => Err(e.to_string()),
        })
}

impl clap::Args for ParamArgs {
    fn augment_args(cmd: Command) -> Command {
        let cmd = cmd
            .arg(
                Arg::new("preset")
                    .long("preset")
                    .value_parser(value_parser!(Preset))
                    .default_value("default")
                    .help(
                        "Base parameter set: `default` (zero-mean masks, NMS, border margin) \
                         or `paper` (the paper's literal method); --config and the flags \
                         below override it",
                    ),
            )
            .arg(
                Arg::new("config")
                    .long("config")
                    .value_name("FILE.json")
                    .value_parser(value_parser!(PathBuf))
                    .help(
                        "Knobs from a JSON object keyed by knob name (e.g. \
                         {\"half_size\": 3}), as an output's \"parameters\" writes them; \
                         knobs it leaves out keep the preset's values, flags override it",
                    ),
            );
        KNOBS.iter().fold(cmd, |cmd, knob| cmd.arg(knob_arg(knob)))
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for ParamArgs {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let mut args = ParamArgs::default();
        args.update_from_arg_matches(matches)?;
        Ok(args)
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        if let Some(&preset) = matches.get_one::<Preset>("preset") {
            self.preset = preset;
        }
        if let Some(path) = matches.get_one::<PathBuf>("config") {
            self.config_file = Some(path.clone());
        }
        for knob in KNOBS {
            if let Some(value) = matches.get_one::<KnobValue>(knob.name) {
                self.knobs.retain(|(name, _)| *name != knob.name);
                self.knobs.push((knob.name, value.clone()));
            }
        }
        Ok(())
    }
}

/// The knob table as Markdown: one row per knob, its defaults read from
/// the library.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| knob (flag) | meaning | takes | default | paper |\n|---|---|---|---|---|\n",
    );
    for knob in KNOBS {
        let unit = if knob.unit.is_empty() {
            String::new()
        } else {
            format!(" ({})", knob.unit)
        };
        let unset = knob.unset.map_or(String::new(), |u| format!(", or {u}"));
        out += &format!(
            "| `{}` (`--{}`) | {} | {}{unset}{unit} | {} | {} |\n",
            knob.name,
            knob.flag(),
            knob.doc.replace('|', "\\|"),
            knob.kind,
            knob.show(&DetectorConfig::default()),
            knob.show(&DetectorConfig::paper()),
        );
    }
    out
}

/// A rejected configuration: the flag to blame and the library's reason.
#[derive(Debug)]
pub struct ConfigError {
    pub flag: String,
    pub reason: String,
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "invalid value for '{}': {}", self.flag, self.reason)
    }
}

impl ParamArgs {
    /// The preset, with the config file and then every explicit flag
    /// applied, validated.
    pub fn config(&self) -> Result<DetectorConfig, ConfigError> {
        let mut config = self.preset.config();
        if let Some(path) = &self.config_file {
            let in_file = |reason: String| ConfigError {
                flag: "--config".into(),
                reason: format!("{}: {reason}", path.display()),
            };
            let text = std::fs::read_to_string(path).map_err(|e| in_file(e.to_string()))?;
            let json: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| in_file(format!("not a JSON object of knobs ({e})")))?;
            config
                .apply_json(&json)
                .map_err(|e| in_file(e.to_string()))?;
        }
        config.apply(self.knobs.iter().cloned()).map_err(blame)?;
        Ok(config)
    }
}

/// The flag of the knob a library error names.
fn blame(error: Error) -> ConfigError {
    match error {
        Error::Config { field, reason } => ConfigError {
            flag: knobs::find(&field).map_or(field, |k| format!("--{}", k.flag())),
            reason,
        },
        other => ConfigError {
            flag: "--preset".into(),
            reason: other.to_string(),
        },
    }
}
