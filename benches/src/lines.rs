//! The text `vitrail bench` prints, one fact per line, and its parser. The parent process of a
//! multi-thread-count run (`--write-results`) reads its children's lines back with [`parse`], so
//! the format is a contract, checked by the tests below:
//!
//! ```text
//! NAME scene WxH TRIANGLES triangles threads N executor EXEC
//! NAME first-frame vitrail MS ms
//! NAME first-frame llvmpipe MS ms
//! NAME vitrail MEDIAN ms/frame (MIN..MAX)
//! NAME llvmpipe MEDIAN ms/frame (MIN..MAX)
//! NAME ratio R
//! NAME mismatch P% pixels
//! NAME peak-rss vitrail MIB MiB
//! NAME peak-rss llvmpipe MIB MiB
//! ```
//!
//! The `peak-rss` lines come from `--memory` runs: one process per scene and renderer, so the
//! figure is that process's high-water mark (`VmHWM`), binary and libraries included.

use std::fmt;

use crate::stats::Summary;

/// Which renderer a measurement is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Vitrail,
    Llvmpipe,
}

impl Side {
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Vitrail => "vitrail",
            Side::Llvmpipe => "llvmpipe",
        }
    }
    fn parse(s: &str) -> Option<Side> {
        match s {
            "vitrail" => Some(Side::Vitrail),
            "llvmpipe" => Some(Side::Llvmpipe),
            _ => None,
        }
    }
}

/// One output line.
#[derive(Clone, Debug, PartialEq)]
pub enum Line {
    Scene {
        name: String,
        size: [u32; 2],
        triangles: u64,
        threads: usize,
        executor: String,
    },
    FirstFrame {
        name: String,
        side: Side,
        ms: f64,
    },
    Frame {
        name: String,
        side: Side,
        summary: Summary,
    },
    /// llvmpipe time / vitrail time: above 1 vitrail is faster.
    Ratio {
        name: String,
        ratio: f64,
    },
    /// Share of pixels of the last frames that differ by more than 3/255 between the sides.
    Mismatch {
        name: String,
        percent: f64,
    },
    /// Peak resident set size of a process that rendered only this scene on only this side.
    PeakRss {
        name: String,
        side: Side,
        mib: f64,
    },
}

impl Line {
    pub fn name(&self) -> &str {
        match self {
            Line::Scene { name, .. }
            | Line::FirstFrame { name, .. }
            | Line::Frame { name, .. }
            | Line::Ratio { name, .. }
            | Line::Mismatch { name, .. }
            | Line::PeakRss { name, .. } => name,
        }
    }
}

impl fmt::Display for Line {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Line::Scene {
                name,
                size,
                triangles,
                threads,
                executor,
            } => write!(
                f,
                "{name} scene {}x{} {triangles} triangles threads {threads} executor {executor}",
                size[0], size[1]
            ),
            Line::FirstFrame { name, side, ms } => {
                write!(f, "{name} first-frame {} {ms:.3} ms", side.as_str())
            }
            Line::Frame {
                name,
                side,
                summary: s,
            } => write!(
                f,
                "{name} {} {:.3} ms/frame ({:.3}..{:.3})",
                side.as_str(),
                s.median_ms,
                s.min_ms,
                s.max_ms
            ),
            Line::Ratio { name, ratio } => write!(f, "{name} ratio {ratio:.3}"),
            Line::Mismatch { name, percent } => write!(f, "{name} mismatch {percent:.2}% pixels"),
            Line::PeakRss { name, side, mib } => {
                write!(f, "{name} peak-rss {} {mib:.1} MiB", side.as_str())
            }
        }
    }
}

fn num<T: std::str::FromStr>(s: &str) -> Option<T> {
    s.parse().ok()
}

/// Parses one line printed by [`Line`]'s `Display`; `None` for anything else (warnings, blank
/// lines), which the caller skips or reports.
pub fn parse(line: &str) -> Option<Line> {
    let w: Vec<&str> = line.split_whitespace().collect();
    let name = (*w.first()?).to_owned();
    match w.as_slice() {
        [
            _,
            "scene",
            size,
            tris,
            "triangles",
            "threads",
            n,
            "executor",
            exec,
        ] => {
            let (a, b) = size.split_once('x')?;
            Some(Line::Scene {
                name,
                size: [num(a)?, num(b)?],
                triangles: num(tris)?,
                threads: num(n)?,
                executor: (*exec).to_owned(),
            })
        }
        [_, "first-frame", side, ms, "ms"] => Some(Line::FirstFrame {
            name,
            side: Side::parse(side)?,
            ms: num(ms)?,
        }),
        [_, side, median, "ms/frame", range] => {
            let range = range.strip_prefix('(')?.strip_suffix(')')?;
            let (lo, hi) = range.split_once("..")?;
            Some(Line::Frame {
                name,
                side: Side::parse(side)?,
                summary: Summary {
                    median_ms: num(median)?,
                    min_ms: num(lo)?,
                    max_ms: num(hi)?,
                    samples: 0,
                },
            })
        }
        [_, "ratio", r] => Some(Line::Ratio {
            name,
            ratio: num(r)?,
        }),
        [_, "mismatch", p, "pixels"] => Some(Line::Mismatch {
            name,
            percent: num(p.strip_suffix('%')?)?,
        }),
        [_, "peak-rss", side, mib, "MiB"] => Some(Line::PeakRss {
            name,
            side: Side::parse(side)?,
            mib: num(mib)?,
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_line_is_the_issue_format() {
        let l = Line::Frame {
            name: "phong20k".into(),
            side: Side::Vitrail,
            summary: Summary {
                median_ms: 9.6,
                min_ms: 9.25,
                max_ms: 12.0,
                samples: 7,
            },
        };
        assert_eq!(
            l.to_string(),
            "phong20k vitrail 9.600 ms/frame (9.250..12.000)"
        );
        let Some(Line::Frame { summary, side, .. }) = parse(&l.to_string()) else {
            panic!("frame line did not parse back");
        };
        assert_eq!(side, Side::Vitrail);
        assert_eq!(
            (summary.median_ms, summary.min_ms, summary.max_ms),
            (9.6, 9.25, 12.0)
        );
    }

    #[test]
    fn every_line_kind_round_trips() {
        let lines = [
            Line::Scene {
                name: "s".into(),
                size: [1024, 768],
                triangles: 20000,
                threads: 2,
                executor: "interp".into(),
            },
            Line::FirstFrame {
                name: "s".into(),
                side: Side::Llvmpipe,
                ms: 41.5,
            },
            Line::Ratio {
                name: "s".into(),
                ratio: 0.25,
            },
            Line::Mismatch {
                name: "s".into(),
                percent: 1.5,
            },
            Line::PeakRss {
                name: "s".into(),
                side: Side::Llvmpipe,
                mib: 212.5,
            },
        ];
        for l in lines {
            assert_eq!(parse(&l.to_string()), Some(l.clone()), "{l}");
        }
        assert_eq!(
            parse("quad llvmpipe 1.000 ms/frame (0.500..2.000)").map(|l| l.name().to_owned()),
            Some("quad".to_owned())
        );
    }

    #[test]
    fn other_text_is_not_a_line() {
        for s in [
            "",
            "warning: the JIT executor is not available",
            "s vitrail 1.0 ms/frame 0.5..2.0",
            "s ratio fast",
            "s gpu 1.0 ms/frame (0.5..2.0)",
        ] {
            assert_eq!(parse(s), None, "{s:?}");
        }
    }
}
