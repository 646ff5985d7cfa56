//! `ascent montecarlo`: samples.csv, statistics.json, footprint.kml, figures and report.html of
//! a problem flown under its dispersions.

use super::{
    commit, default_out_dir, encode_error, end_bar, interrupted, parse_sets, prepare_out,
    problem_sha256, progress_bar, thread_pool, CommandError, EXIT_INTERRUPTED, INTERRUPTED,
};
use crate::batch::{RunId, Shard};
use crate::montecarlo::statistics::{self, Footprint, Probability};
use crate::montecarlo::{MonteCarlo, Plan, Sample};
use crate::problem::{self, Issue, ProblemError, Source};
use crate::report::{html, json_bytes, number, plots, OutputSet};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What `ascent montecarlo` was asked.
#[derive(Debug, Clone, Default)]
pub struct MonteCarloArgs {
    /// Samples (default: the problem's `montecarlo.samples`, else 1,000).
    pub samples: Option<usize>,
    /// Seed (default: the problem's `montecarlo.seed`, else 1).
    pub seed: Option<u64>,
    /// Output directory.
    pub out: Option<PathBuf>,
    /// Threads.
    pub threads: Option<usize>,
    /// `--set` overrides.
    pub sets: Vec<String>,
    /// `K/N`: run only the samples i with i mod N = K and write their shard file.
    pub shard: Option<String>,
}

/// Impact points drawn per body in the KML (the statistics use every one).
const KML_POINTS: usize = 2000;

fn refuse(file: &str, path: &str, found: String, allowed: &str) -> CommandError {
    ProblemError::Invalid {
        file: file.to_string(),
        issues: vec![Issue {
            path: path.into(),
            found,
            allowed: allowed.into(),
        }],
    }
    .into()
}

/// `ascent montecarlo`: the human summary and the exit code (0 when every sample ran, whatever
/// it reached; 130 when interrupted, with the statistics of the samples done).
pub fn montecarlo(file: &Path, args: &MonteCarloArgs) -> Result<(String, i32), CommandError> {
    let name = file.display().to_string();
    let overrides = parse_sets(&args.sets)?;
    let source = Source::file(file);
    let (typed, value) = problem::load_from(&source, file, &overrides)?;
    super::plausibility(file, &typed)?;
    check_dispersed(&name, &typed, args.samples)?;
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(CommandError::Input)?;
    let pool = thread_pool(args.threads)?;
    let default_dir = default_out_dir(file, "montecarlo");
    let dir = prepare_out(&args.out.clone().unwrap_or_else(|| match shard {
        Some(_) => default_dir.join("shards"),
        None => default_dir,
    }))?;
    let runner = MonteCarlo::new(&value, &typed, source.clone(), args.samples, args.seed)
        .map_err(CommandError::Run)?;
    let mc = &runner.plan;
    let bar = progress_bar(mc.samples as u64, "flights");
    catch_and_announce(&name, mc, &bar);
    let started = std::time::Instant::now();
    let samples = pool.install(|| {
        runner.run(
            shard.unwrap_or(Shard::WHOLE),
            Some(&INTERRUPTED),
            Some(&bar),
        )
    });
    end_bar(&bar);
    let wall = started.elapsed().as_secs_f64();
    let sha = problem_sha256(&value);
    if let Some(shard) = shard {
        let run = RunId {
            kind: "montecarlo".into(),
            problem_sha256: sha,
            ascent_version: env!("CARGO_PKG_VERSION").into(),
            seed: mc.seed,
            total: mc.samples,
            shard_count: shard.count,
        };
        return super::write_shard(&mc.name, run, shard, mc, samples, ("samples", wall), &dir);
    }
    let stats = Statistics::of(mc, &samples);
    commit(write_outputs(mc, &samples, &stats, &sha)?, &dir)?;
    let code = if interrupted() { EXIT_INTERRUPTED } else { 0 };
    Ok((
        console(
            &name,
            mc,
            &stats,
            Some((wall, pool.current_num_threads())),
            &dir,
        ),
        code,
    ))
}

/// A problem a Monte Carlo can fly, and a sample count it accepts (bad input otherwise).
pub fn check_dispersed(
    name: &str,
    typed: &problem::Problem,
    samples: Option<usize>,
) -> Result<(), CommandError> {
    if typed.dispersions.is_empty() {
        return Err(refuse(
            name,
            "dispersions",
            "none".into(),
            "allowed: a list of dispersed numbers, e.g. [{\"path\": \"launch.elevation_deg\", \"normal\": {\"sigma\": 0.25}}]",
        ));
    }
    if let Some(n) = samples {
        if n == 0 || n > 10_000_000 {
            return Err(CommandError::Input(format!(
                "--samples: found {n}; allowed: 1 to 10,000,000"
            )));
        }
    }
    Ok(())
}

/// A finished Monte Carlo: what its files are written from (its samples in index order).
#[derive(Debug, Clone)]
pub struct MonteCarloRecord {
    /// What was flown.
    pub plan: Plan,
    /// The samples flown.
    pub samples: Vec<Sample>,
    /// SHA-256 of the problem's JSON.
    pub sha: String,
}

impl MonteCarloRecord {
    /// `samples.csv`.
    pub fn samples_csv(&self) -> Result<Vec<u8>, CommandError> {
        samples_csv(&self.plan, &self.samples)
    }

    /// `statistics.json`.
    pub fn statistics_json(&self) -> Result<Vec<u8>, CommandError> {
        let stats = Statistics::of(&self.plan, &self.samples);
        json_bytes(&statistics_json(&self.plan, &stats, &self.sha)).map_err(|e| encode_error(&e))
    }

    /// Every file `ascent montecarlo` writes.
    pub fn outputs(&self) -> Result<OutputSet, CommandError> {
        let stats = Statistics::of(&self.plan, &self.samples);
        write_outputs(&self.plan, &self.samples, &stats, &self.sha)
    }
}

/// Write the outputs of a whole run (its samples in index order) into `dir`: what
/// `ascent montecarlo` writes, and what `ascent merge` writes from the shards.
pub(super) fn write_run(
    mc: &Plan,
    samples: &[Sample],
    sha: &str,
    dir: &Path,
) -> Result<String, CommandError> {
    let stats = Statistics::of(mc, samples);
    commit(write_outputs(mc, samples, &stats, sha)?, dir)?;
    Ok(console(&mc.name, mc, &stats, None, dir))
}

fn catch_and_announce(name: &str, mc: &Plan, bar: &indicatif::ProgressBar) {
    super::catch_interrupt();
    bar.suspend(|| {
        eprintln!(
            "{name}: {} dispersed flights of {} numbers, seed {}; Ctrl-C stops and keeps the flights done",
            mc.samples,
            mc.dispersions.len(),
            mc.seed
        )
    });
}

/// What the samples add up to.
struct Statistics {
    flown: usize,
    statuses: BTreeMap<String, usize>,
    success: Probability,
    in_orbit: Option<Probability>,
    meets: Option<Probability>,
    outputs: Vec<(String, Option<statistics::Moments>)>,
    footprints: Vec<Footprint>,
    /// Per output, its variance over the dispersed inputs.
    variance: Vec<(String, Option<statistics::Breakdown>)>,
}

impl Statistics {
    fn of(mc: &Plan, samples: &[Sample]) -> Self {
        let n = samples.len();
        let mut statuses = BTreeMap::new();
        for s in samples {
            *statuses.entry(s.status.clone()).or_insert(0) += 1;
        }
        let count = |f: &dyn Fn(&Sample) -> bool| samples.iter().filter(|s| f(s)).count();
        let outputs = mc
            .outputs
            .iter()
            .enumerate()
            .map(|(k, q)| {
                let v: Vec<f64> = samples.iter().map(|s| s.outputs[k]).collect();
                (q.clone(), statistics::moments(&v))
            })
            .collect();
        let inputs: Vec<Vec<f64>> = samples.iter().map(|s| s.inputs.clone()).collect();
        let variance = mc
            .outputs
            .iter()
            .enumerate()
            .map(|(k, q)| {
                let v: Vec<f64> = samples.iter().map(|s| s.outputs[k]).collect();
                (q.clone(), statistics::variance_breakdown(&inputs, &v))
            })
            .collect();
        let footprints = mc
            .bodies
            .iter()
            .enumerate()
            .filter_map(|(b, body)| {
                let pts: Vec<(f64, f64)> = samples.iter().filter_map(|s| s.impacts[b]).collect();
                statistics::footprint(body, &pts)
            })
            .collect();
        Statistics {
            flown: n,
            statuses,
            success: statistics::probability(count(&|s| s.success), n),
            in_orbit: mc
                .orbital
                .then(|| statistics::probability(count(&|s| s.in_orbit == Some(true)), n)),
            meets: (!mc.requirements.is_empty())
                .then(|| statistics::probability(count(&|s| s.meets), n)),
            outputs,
            footprints,
            variance,
        }
    }
}

/// One row of variance.csv.
#[derive(serde::Serialize)]
struct VarianceRow<'a> {
    output: &'a str,
    input: &'a str,
    first_order_share: f64,
    share_of_variance: f64,
    standardised_coefficient: f64,
    correlation: f64,
    r2_linear: f64,
    samples: usize,
}

/// variance.csv: each output's variance shared out over the dispersed inputs (largest first).
fn variance_csv(mc: &Plan, st: &Statistics) -> Result<Vec<u8>, CommandError> {
    let mut rows = Vec::new();
    for (q, b) in &st.variance {
        let Some(b) = b else {
            continue;
        };
        let mut order: Vec<usize> = (0..b.inputs.len()).collect();
        order.sort_by(|&i, &j| {
            b.first_order[j]
                .total_cmp(&b.first_order[i])
                .then(i.cmp(&j))
        });
        for j in order {
            let (src, share, r) = b.inputs[j];
            rows.push(VarianceRow {
                output: q,
                input: &mc.dispersions[j].path,
                first_order_share: b.first_order[j],
                share_of_variance: share,
                standardised_coefficient: src,
                correlation: r,
                r2_linear: b.r2_linear,
                samples: b.samples,
            });
        }
    }
    crate::report::tables::csv_bytes(&rows).map_err(|e| encode_error(&e))
}

/// samples.csv: one row per sample.
fn samples_csv(mc: &Plan, samples: &[Sample]) -> Result<Vec<u8>, CommandError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["index".to_string()];
    header.extend(mc.dispersions.iter().map(|d| d.path.clone()));
    header.extend(["status", "in_orbit", "meets_requirements"].map(String::from));
    header.extend(mc.outputs.iter().cloned());
    for b in &mc.bodies {
        header.push(format!("{b}_impact_geodetic_latitude_deg"));
        header.push(format!("{b}_impact_longitude_deg"));
    }
    header.push("message".into());
    w.write_record(&header).map_err(|e| encode_error(&e))?;
    let num = |x: f64| {
        if x.is_finite() {
            x.to_string()
        } else {
            String::new()
        }
    };
    for s in samples {
        let mut row = vec![s.index.to_string()];
        row.extend(s.inputs.iter().map(|&x| num(x)));
        row.push(s.status.clone());
        row.push(s.in_orbit.map_or(String::new(), |b| b.to_string()));
        row.push(s.meets.to_string());
        row.extend(s.outputs.iter().map(|&x| num(x)));
        for i in &s.impacts {
            row.push(i.map_or(String::new(), |p| num(p.0)));
            row.push(i.map_or(String::new(), |p| num(p.1)));
        }
        row.push(s.message.clone().unwrap_or_default());
        w.write_record(&row).map_err(|e| encode_error(&e))?;
    }
    w.into_inner().map_err(|e| encode_error(&e))
}

/// statistics.json.
fn statistics_json(mc: &Plan, st: &Statistics, sha: &str) -> Value {
    let outputs: serde_json::Map<String, Value> = st
        .outputs
        .iter()
        .map(|(q, m)| (q.clone(), json!(m)))
        .collect();
    json!({
        "name": mc.name,
        "problem_sha256": sha,
        "ascent_version": env!("CARGO_PKG_VERSION"),
        "seed": mc.seed,
        "samples_requested": mc.samples,
        "samples_flown": st.flown,
        "interrupted": st.flown < mc.samples,
        "dispersions": mc.dispersions,
        "requirements": mc.requirements,
        "statuses": st.statuses,
        "success": st.success,
        "in_orbit": st.in_orbit,
        "meets_requirements": st.meets,
        "outputs": outputs,
        "footprints": st.footprints,
        "variance": st
            .variance
            .iter()
            .filter_map(|(q, b)| b.as_ref().map(|b| (q.clone(), json!({
                "r2_linear": b.r2_linear,
                "samples": b.samples,
                "share_of_variance": mc
                    .dispersions
                    .iter()
                    .zip(&b.inputs)
                    .map(|(d, i)| (d.path.clone(), json!(i.1)))
                    .collect::<serde_json::Map<String, Value>>(),
                "first_order_share": mc
                    .dispersions
                    .iter()
                    .zip(&b.first_order)
                    .map(|(d, s)| (d.path.clone(), json!(s)))
                    .collect::<serde_json::Map<String, Value>>(),
            }))))
            .collect::<serde_json::Map<String, Value>>(),
    })
}

/// The output files.
fn write_outputs(
    mc: &Plan,
    samples: &[Sample],
    st: &Statistics,
    sha: &str,
) -> Result<OutputSet, CommandError> {
    let mut out = OutputSet::new();
    out.add("samples.csv", samples_csv(mc, samples)?);
    out.add("variance.csv", variance_csv(mc, st)?);
    out.add(
        "statistics.json",
        json_bytes(&statistics_json(mc, st, sha)).map_err(|e| encode_error(&e))?,
    );
    let mut figures: Vec<(&str, &str)> = Vec::new();
    let mut files: Vec<(&str, &str)> = vec![
        (
            "samples.csv",
            "every sample: its dispersed inputs, status, outputs and impact points",
        ),
        (
            "statistics.json",
            "moments and percentiles, probabilities with Wilson intervals, footprints",
        ),
        (
            "variance.csv",
            "each output's variance shared out over the dispersed inputs: first-order (main \
             effect, any shape) shares, and the linear fit's standardised coefficients and R^2",
        ),
    ];
    if !st.footprints.is_empty() {
        out.add(
            "footprint.kml",
            footprint_kml(&mc.name, mc, samples, st).into_bytes(),
        );
        files.push((
            "footprint.kml",
            "impact points and 50/90/99 % ellipses per body (Google Earth)",
        ));
        super::add_figure(
            &mut out,
            "impacts",
            &impacts_figure(&mc.name, mc, samples, st),
        )?;
        figures.push(("impacts.png", "Impact points and ellipses"));
    }
    if let Some(fig) = requirements_figure(mc, samples, st) {
        super::add_figure(&mut out, "requirements", &fig)?;
        figures.push((
            "requirements.png",
            "The probability of meeting each requirement",
        ));
    }
    if let Some(fig) = distributions_figure(&mc.name, mc, samples) {
        super::add_figure(&mut out, "distributions", &fig)?;
        figures.push(("distributions.png", "Distributions"));
    }
    let page = html::page(
        &format!("{}: Monte Carlo", mc.name),
        &report_sections(mc, st),
        &figures,
        &files,
    );
    out.add("report.html", page.into_bytes());
    Ok(out)
}

fn share(p: &Probability) -> String {
    format!(
        "{:.1} % ({} of {}; 95 % Wilson {:.1}-{:.1} %)",
        100.0 * p.estimate,
        p.successes,
        p.trials,
        100.0 * p.wilson_low_95,
        100.0 * p.wilson_high_95
    )
}

/// What a run stopped by Ctrl-C says after its count of flights (nothing for a whole run).
fn interrupted_note(mc: &Plan, st: &Statistics) -> &'static str {
    if st.flown < mc.samples {
        ": interrupted by Ctrl-C; the statistics are of the flights done"
    } else {
        ""
    }
}

fn report_sections(mc: &Plan, st: &Statistics) -> String {
    let mut rows = vec![
        (
            "samples".to_string(),
            format!(
                "{} of {} (seed {}){}",
                st.flown,
                mc.samples,
                mc.seed,
                interrupted_note(mc, st).to_uppercase()
            ),
        ),
        (
            "flights ending as the stop says".to_string(),
            share(&st.success),
        ),
    ];
    if let Some(p) = &st.in_orbit {
        rows.push(("in a lasting orbit".into(), share(p)));
    }
    if let Some(p) = &st.meets {
        let req: Vec<String> = mc
            .requirements
            .iter()
            .map(|r| format!("{} {} {}", r.quantity, r.op.symbol(), number(r.value)))
            .collect();
        rows.push((format!("meeting {}", req.join(" and ")), share(p)));
    }
    for (status, n) in &st.statuses {
        rows.push((format!("status {status}"), n.to_string()));
    }
    let mut out = html::section("Probabilities", &rows);
    let d: Vec<(String, String)> = mc
        .dispersions
        .iter()
        .zip(&mc.nominal)
        .map(|(d, &nominal)| {
            (
                d.path.clone(),
                format!("{}. {}", d.describe(nominal), d.notes.join(" ")),
            )
        })
        .collect();
    out.push_str(&html::section("Dispersions", &d));
    let o: Vec<(String, String)> = st
        .outputs
        .iter()
        .filter_map(|(q, m)| {
            m.as_ref().map(|m| {
                (
                    q.clone(),
                    format!(
                        "mean {}, sigma {}, 1 % {}, 50 % {}, 99 % {} ({} samples)",
                        number(m.mean),
                        number(m.standard_deviation),
                        number(m.p1),
                        number(m.p50),
                        number(m.p99),
                        m.count
                    ),
                )
            })
        })
        .collect();
    out.push_str(&html::section("Outputs", &o));
    let f: Vec<(String, String)> = st
        .footprints
        .iter()
        .flat_map(|f| {
            f.ellipses.iter().map(move |e| {
                (
                    format!("{} {:.0} % ellipse", f.body, 100.0 * e.share),
                    format!(
                        "{:.2} x {:.2} km, major axis {:.1} deg, holds {:.1} % of {} impacts; centre {:.4}, {:.4} deg",
                        e.semi_major_m / 1e3,
                        e.semi_minor_m / 1e3,
                        e.major_axis_azimuth_deg,
                        100.0 * e.contains,
                        f.impacts,
                        f.mean_geodetic_latitude_deg,
                        f.mean_longitude_deg
                    ),
                )
            })
        })
        .collect();
    if !f.is_empty() {
        out.push_str(&html::section("Impact footprints (semi-axes)", &f));
    }
    out
}

/// footprint.kml: per body, its ellipses and (up to [`KML_POINTS`]) impact points.
fn footprint_kml(name: &str, mc: &Plan, samples: &[Sample], st: &Statistics) -> String {
    use crate::report::escape;
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n");
    out.push_str(&format!("<name>{} footprints</name>\n", escape(name)));
    out.push_str("<Style id=\"ellipse\"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle></Style>\n");
    for f in &st.footprints {
        out.push_str(&format!("<Folder><name>{}</name>\n", escape(&f.body)));
        for e in &f.ellipses {
            out.push_str(&format!(
                "<Placemark><name>{} {:.0} %</name><styleUrl>#ellipse</styleUrl><LineString><tessellate>1</tessellate><coordinates>\n",
                escape(&f.body),
                100.0 * e.share
            ));
            for (lat, lon) in statistics::outline(f, e, 72) {
                out.push_str(&format!("{lon:.6},{lat:.6},0\n"));
            }
            out.push_str("</coordinates></LineString></Placemark>\n");
        }
        let b = mc.bodies.iter().position(|x| *x == f.body).unwrap_or(0);
        for s in samples
            .iter()
            .filter(|s| s.impacts[b].is_some())
            .take(KML_POINTS)
        {
            if let Some((lat, lon)) = s.impacts[b] {
                out.push_str(&format!(
                    "<Placemark><name>{}</name><Point><coordinates>{lon:.6},{lat:.6},0</coordinates></Point></Placemark>\n",
                    s.index
                ));
            }
        }
        out.push_str("</Folder>\n");
    }
    out.push_str("</Document>\n</kml>\n");
    out
}

/// Impact points (km east and north of each body's mean) with their ellipses, a panel a body.
fn impacts_figure(name: &str, mc: &Plan, samples: &[Sample], st: &Statistics) -> plots::Figure {
    let panels: Vec<plots::Panel> = st
        .footprints
        .iter()
        .take(6)
        .map(|f| {
            let b = mc.bodies.iter().position(|x| *x == f.body).unwrap_or(0);
            let pts: Vec<(f64, f64)> = samples.iter().filter_map(|s| s.impacts[b]).collect();
            let en =
                statistics::east_north(&pts, f.mean_geodetic_latitude_deg, f.mean_longitude_deg);
            let mut series = vec![plots::Series {
                label: "impacts".into(),
                points: en.iter().map(|p| (p.0 / 1e3, p.1 / 1e3)).collect(),
                scatter: true,
                colour: 0,
            }];
            for (k, e) in f.ellipses.iter().enumerate() {
                let outline = statistics::outline(f, e, 72);
                let en = statistics::east_north(
                    &outline,
                    f.mean_geodetic_latitude_deg,
                    f.mean_longitude_deg,
                );
                series.push(plots::Series {
                    label: format!(
                        "{:.0} % ellipse (holds {:.1} %)",
                        100.0 * e.share,
                        100.0 * e.contains
                    ),
                    points: en.iter().map(|p| (p.0 / 1e3, p.1 / 1e3)).collect(),
                    scatter: false,
                    colour: k + 1,
                });
            }
            plots::Panel {
                title: format!(
                    "{} ({} impacts, centre {:.3}, {:.3} deg)",
                    f.body, f.impacts, f.mean_geodetic_latitude_deg, f.mean_longitude_deg
                ),
                x_label: "east of the mean [km]".into(),
                y_label: "north of the mean [km]".into(),
                series,
                markers: Vec::new(),
                log_x: false,
                aspect: Some(1.0),
            }
        })
        .collect();
    let rows = panels.len().div_ceil(2) as u32;
    plots::Figure {
        title: format!("{name}: impact footprints"),
        columns: 2.min(panels.len()),
        panels,
        size: (1400, 520 * rows + 60),
    }
}

/// For each requirement, the share of flights reaching each value of its quantity (at least it,
/// for `>=`; at most, for `<=`) with the requirement marked by its probability; the last panel
/// the probability of meeting them all and of a lasting orbit.
fn requirements_figure(mc: &Plan, samples: &[Sample], st: &Statistics) -> Option<plots::Figure> {
    if mc.requirements.is_empty() || samples.is_empty() {
        return None;
    }
    let mut panels: Vec<plots::Panel> = mc
        .requirements
        .iter()
        .filter_map(|r| requirement_panel(mc, samples, r))
        .collect();
    panels.push(probability_panel(st));
    let rows = panels.len().div_ceil(2) as u32;
    Some(plots::Figure {
        title: format!("{}: the probability of the mission", mc.name),
        columns: 2.min(panels.len()),
        panels,
        size: (1400, 420 * rows + 60),
    })
}

/// The share of flights reaching each value of requirement `r`'s quantity, the requirement
/// marked by its probability.
fn requirement_panel(
    mc: &Plan,
    samples: &[Sample],
    r: &crate::problem::study::Constraint,
) -> Option<plots::Panel> {
    let n = samples.len() as f64;
    let k = mc.outputs.iter().position(|o| *o == r.quantity)?;
    let at_least = r.op == crate::problem::study::Op::AtLeast;
    let mut v: Vec<f64> = samples
        .iter()
        .map(|s| s.outputs[k])
        .filter(|x| x.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    let (x_label, scale) = plots::quantity_axis(&r.quantity, plots::magnitude(v.iter().copied()));
    let m = v.len();
    let points: Vec<(f64, f64)> = v
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let share = if at_least {
                (m - i) as f64 / n
            } else {
                (i + 1) as f64 / n
            };
            (x * scale, 100.0 * share)
        })
        .collect();
    let met = v
        .iter()
        .filter(|&&x| if at_least { x >= r.value } else { x <= r.value })
        .count();
    Some(plots::Panel {
        title: format!("{} {} {}", r.quantity, r.op.symbol(), number(r.value)),
        x_label,
        y_label: format!(
            "flights {} the value [%]",
            if at_least {
                "at or above"
            } else {
                "at or below"
            }
        ),
        series: vec![plots::Series {
            label: format!("{m} flights"),
            points,
            scatter: false,
            colour: 0,
        }],
        markers: vec![plots::Marker {
            at: (r.value * scale, 100.0 * met as f64 / n),
            label: format!("{:.1} % meet it", 100.0 * met as f64 / n),
        }],
        log_x: false,
        aspect: None,
    })
}

/// P(all requirements) and P(lasting orbit) as bars, with their Wilson intervals.
fn probability_panel(st: &Statistics) -> plots::Panel {
    let mut bars = Vec::new();
    let mut bar = |x: f64, p: &Probability, colour: usize, label: &str| {
        bars.push(plots::Series {
            label: format!(
                "{label}: {:.1} % ({:.1}-{:.1} %)",
                100.0 * p.estimate,
                100.0 * p.wilson_low_95,
                100.0 * p.wilson_high_95
            ),
            points: vec![
                (x - 0.3, 0.0),
                (x - 0.3, 100.0 * p.estimate),
                (x + 0.3, 100.0 * p.estimate),
                (x + 0.3, 0.0),
            ],
            scatter: false,
            colour,
        });
    };
    if let Some(p) = &st.meets {
        bar(1.0, p, 1, "all requirements");
    }
    if let Some(p) = &st.in_orbit {
        bar(2.0, p, 2, "a lasting orbit");
    }
    plots::Panel {
        title: "Probabilities (95 % Wilson intervals in the legend)".into(),
        x_label: "1: every requirement, 2: a lasting orbit".into(),
        y_label: "flights [%]".into(),
        series: bars,
        markers: Vec::new(),
        log_x: false,
        aspect: None,
    }
}

/// Histograms of the outputs (the requirements' quantities first), up to six.
fn distributions_figure(name: &str, mc: &Plan, samples: &[Sample]) -> Option<plots::Figure> {
    let mut order: Vec<usize> = mc
        .requirements
        .iter()
        .filter_map(|r| mc.outputs.iter().position(|o| *o == r.quantity))
        .collect();
    for k in 0..mc.outputs.len() {
        if !order.contains(&k) {
            order.push(k);
        }
    }
    let panels: Vec<plots::Panel> = order
        .into_iter()
        .filter_map(|k| {
            let v: Vec<f64> = samples
                .iter()
                .map(|s| s.outputs[k])
                .filter(|x| x.is_finite())
                .collect();
            histogram(&mc.outputs[k], &v)
        })
        .take(6)
        .collect();
    if panels.is_empty() {
        return None;
    }
    let rows = panels.len().div_ceil(2) as u32;
    Some(plots::Figure {
        title: format!("{name}: distributions"),
        columns: 2.min(panels.len()),
        panels,
        size: (1400, 380 * rows + 60),
    })
}

/// A 30-bin histogram of `v` as a stepped line; `None` for fewer than 2 distinct values.
fn histogram(quantity: &str, v: &[f64]) -> Option<plots::Panel> {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if v.len() < 2 || hi <= lo {
        return None;
    }
    let (label, scale) = plots::quantity_axis(quantity, plots::magnitude(v.iter().copied()));
    let bins = 30;
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for &x in v {
        counts[(((x - lo) / width) as usize).min(bins - 1)] += 1;
    }
    let mut points = Vec::with_capacity(2 * bins + 2);
    points.push((lo * scale, 0.0));
    for (i, &c) in counts.iter().enumerate() {
        let a = lo + width * i as f64;
        points.push((a * scale, c as f64));
        points.push(((a + width) * scale, c as f64));
    }
    points.push((hi * scale, 0.0));
    Some(plots::Panel {
        title: quantity.to_string(),
        x_label: label,
        y_label: "samples".into(),
        series: vec![plots::Series {
            label: format!("{} samples", v.len()),
            points,
            scatter: false,
            colour: 0,
        }],
        markers: Vec::new(),
        log_x: false,
        aspect: None,
    })
}

fn console(
    name: &str,
    mc: &Plan,
    st: &Statistics,
    timing: Option<(f64, usize)>,
    dir: &Path,
) -> String {
    let how = timing.map_or(" (merged from shards)".to_string(), |(wall, threads)| {
        format!(" in {wall:.2} s on {threads} threads")
    });
    let mut lines = vec![format!(
        "{name}: {} of {} dispersed flights{how} (seed {}){}",
        st.flown,
        mc.samples,
        mc.seed,
        interrupted_note(mc, st)
    )];
    lines.push(format!("  ending as the stop says: {}", share(&st.success)));
    if let Some(p) = &st.in_orbit {
        lines.push(format!("  in a lasting orbit: {}", share(p)));
    }
    if let Some(p) = &st.meets {
        lines.push(format!("  meeting the requirements: {}", share(p)));
    }
    for f in &st.footprints {
        if let Some(e) = f.ellipses.iter().find(|e| e.share == 0.9) {
            lines.push(format!(
                "  {} lands around {:.4}, {:.4} deg: 90 % ellipse {:.1} x {:.1} km",
                f.body,
                f.mean_geodetic_latitude_deg,
                f.mean_longitude_deg,
                e.semi_major_m / 1e3,
                e.semi_minor_m / 1e3
            ));
        }
    }
    lines.push(format!("  outputs in {}", dir.display()));
    lines.join("\n")
}
