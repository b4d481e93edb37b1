//! `optcorner masks`: print one of the twelve type masks or a symmetric model
//! mask, as the paper prints them (Fig. 5: type 1 × 20; Fig. 2: 60° × 10).

use std::fmt::Write;
use std::process::ExitCode;

use clap::{ArgGroup, Args};
use optcorner::masks::{symmetric_model_mask, CornerType, Mask, TypeMask};

use super::emit;

#[derive(Args, Debug)]
#[command(
    group(ArgGroup::new("which").required(true).args(["corner_type", "symmetric", "all"])),
    after_help = "Examples:\n  \
        optcorner masks --type 1 --scale 20       # paper Fig. 5\n  \
        optcorner masks --symmetric 60 --scale 10 # paper Fig. 2\n  \
        optcorner masks --all --scale 20          # all twelve types (Fig. 4)"
)]
pub struct MasksArgs {
    /// Side length of the square mask, odd, 2n+1 (3 to 65).
    #[arg(long, value_name = "SIDE", default_value_t = 9, allow_negative_numbers = true,
          value_parser = parse_size)]
    pub size: usize,

    /// Corner type 1..=12: 1–4 one bright quadrant (I–IV), 5–8 two adjacent
    /// quadrants (I+II, II+III, III+IV, IV+I), 9–12 all but one (IV, I, II, III).
    #[arg(long = "type", value_name = "K", allow_negative_numbers = true,
          value_parser = super::whole_in(1, 12))]
    pub corner_type: Option<u64>,

    /// Instead of a type mask, the symmetric model mask of a corner with
    /// this opening angle in degrees (0 < DEG < 180), bisected by +x.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_angle)]
    pub symmetric: Option<f64>,

    /// All twelve type masks, each after a line `type K NAME`, separated by
    /// blank lines.
    #[arg(long)]
    pub all: bool,

    /// The cone's exponential constant z (paper Eq. 6), in (0, 10].
    #[arg(long, value_name = "Z", default_value_t = 0.2, allow_negative_numbers = true,
          value_parser = parse_z)]
    pub z: f64,

    /// Print trunc(S·g) as integers, as the paper's figures do. Without it
    /// the mask is printed as floats with six decimals.
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = parse_finite)]
    pub scale: Option<f64>,
}

pub fn run(args: &MasksArgs) -> ExitCode {
    let half_size = args.size / 2;
    if args.all {
        let mut text = String::new();
        for (i, t) in CornerType::ALL.into_iter().enumerate() {
            if i > 0 {
                text.push('\n');
            }
            let _ = writeln!(text, "type {} {}", t.number(), t.name());
            text.push_str(&format_mask(
                &TypeMask::new(t, half_size, args.z).mask,
                args.scale,
            ));
        }
        return emit(&text);
    }
    // clap's required group gives exactly one of --type and --symmetric.
    let mask: Mask = match args.symmetric {
        Some(theta) => symmetric_model_mask(theta, half_size, args.z),
        None => {
            let k = args.corner_type.unwrap_or(1);
            // The parser allows only 1..=12.
            let Some(t) = u32::try_from(k).ok().and_then(CornerType::from_number) else {
                super::report_error(format_args!("no corner type {k}; types are 1 to 12"));
                return ExitCode::from(2);
            };
            TypeMask::new(t, half_size, args.z).mask
        }
    };
    emit(&format_mask(&mask, args.scale))
}

/// One row per line, top row first, values separated by single spaces.
pub fn format_mask(mask: &Mask, scale: Option<f64>) -> String {
    let mut text = String::new();
    match scale {
        Some(s) => {
            for row in mask.scaled_truncated(s) {
                let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
                let _ = writeln!(text, "{}", cells.join(" "));
            }
        }
        None => {
            for row in mask.rows() {
                let cells: Vec<String> = row
                    .iter()
                    .map(|v| {
                        let s = format!("{v:.6}");
                        // No "-0.000000" for zeros and tiny negatives.
                        if s.trim_start_matches('-')
                            .bytes()
                            .all(|b| b == b'0' || b == b'.')
                        {
                            s.trim_start_matches('-').to_string()
                        } else {
                            s
                        }
                    })
                    .collect();
                let _ = writeln!(text, "{}", cells.join(" "));
            }
        }
    }
    text
}

/// The largest mask printed: masks are built on the CPU, so the GPU's
/// limit on the half-size (`config::MAX_HALF_SIZE`) does not apply.
const MAX_SIDE: usize = 65;

fn parse_size(s: &str) -> Result<usize, String> {
    let side: usize = s
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if side < 3 || side.is_multiple_of(2) || side > MAX_SIDE {
        return Err(format!(
            "mask side must be odd and between 3 and {MAX_SIDE} (2n+1), got {side}"
        ));
    }
    Ok(side)
}

fn parse_finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a finite number")),
    }
}

fn parse_z(s: &str) -> Result<f64, String> {
    let z = parse_finite(s)?;
    if z > 0.0 && z <= 10.0 {
        Ok(z)
    } else {
        Err(format!("z must be in (0, 10], got {z}"))
    }
}

fn parse_angle(s: &str) -> Result<f64, String> {
    let theta = parse_finite(s)?;
    if theta > 0.0 && theta < 180.0 {
        Ok(theta)
    } else {
        Err(format!(
            "the opening angle must be between 0 and 180 degrees (exclusive), got {theta}"
        ))
    }
}
