//! `hatbox list [--json]`: the maps, samplers, targets, tests, environment-map scenes and
//! envmap samplers that exist.
//!
//! Each sampler is built at its listing parameters (`SamplerEntry::listing_params`: cone
//! samplers with `theta_max = 0.5`, lobe samplers at a moderate lobe) to read its info; one that fails to build is listed with the error and makes the exit code 1,
//! since the registry itself is then broken.

use super::stdout::say;
use super::Outcome;
use hatbox::samplers::Uniforms;

#[derive(clap::Args, Debug)]
pub struct ListArgs {
    /// Print the list as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `theta_max` the listing builds cone samplers with.
const LIST_THETA_MAX: f64 = hatbox::samplers::LISTING_THETA_MAX;

#[derive(serde::Serialize)]
struct Listing {
    maps: Vec<MapRow>,
    samplers: Vec<SamplerRow>,
    targets: Vec<&'static str>,
    /// The test entries a suite's `tests` list takes, per check kind.
    tests: Vec<TestsRow>,
    /// Procedural environment-map scenes (names for the `scenes` of an envmap check).
    scenes: Vec<SceneRow>,
    /// Importance samplers of environment maps (chosen by the envmap kind per parametrization).
    envmap_samplers: Vec<EnvSamplerRow>,
}

#[derive(serde::Serialize)]
struct SceneRow {
    name: &'static str,
    summary: &'static str,
}

#[derive(serde::Serialize)]
struct EnvSamplerRow {
    name: &'static str,
    /// The parametrization its map must be in (none: any, it ignores the map).
    parametrization: Option<&'static str>,
    known_defect: bool,
    defect: Option<&'static str>,
    warp_ops: &'static str,
}

#[derive(serde::Serialize)]
struct TestsRow {
    kind: &'static str,
    forms: Vec<&'static str>,
}

fn tests() -> Vec<TestsRow> {
    use hatbox::suite::test_spec::*;
    vec![
        TestsRow {
            kind: "uniformity",
            forms: UNIFORMITY_FORMS.to_vec(),
        },
        TestsRow {
            kind: "density",
            forms: UNIFORMITY_FORMS.to_vec(),
        },
        TestsRow {
            kind: "jacobian",
            forms: JACOBIAN_FORMS.to_vec(),
        },
        TestsRow {
            kind: "precision",
            forms: PRECISION_TESTS.to_vec(),
        },
        TestsRow {
            kind: "timing",
            forms: TIMING_TESTS.to_vec(),
        },
        TestsRow {
            kind: "envmap",
            forms: ENVMAP_TESTS.to_vec(),
        },
        TestsRow {
            kind: "compare",
            forms: COMPARE_TESTS.to_vec(),
        },
    ]
}

#[derive(serde::Serialize)]
struct MapRow {
    name: &'static str,
    summary: &'static str,
    equal_area: bool,
    /// Texel grid width over height.
    aspect: usize,
}

#[derive(serde::Serialize)]
struct SamplerRow {
    name: &'static str,
    summary: &'static str,
    precisions: [&'static str; 2],
    /// Parameters the listing built it with (`theta_max`, when it needs one).
    theta_max: Option<f64>,
    /// The scalar parameter it takes (`theta_max`, `kappa`, `g`, `alpha`, `exponent`), if any.
    param: Option<ParamRow>,
    /// A second scalar parameter it takes beside `param` (`theta_i` of the GGX visible
    /// normals), if any.
    second_param: Option<ParamRow>,
    /// What it claims to sample, as `hatbox check --expect` spells it.
    target: Option<String>,
    /// The density it really has, where that differs from `target`.
    true_density: Option<String>,
    uniforms: Option<Uniforms>,
    map: Option<&'static str>,
    known_defect: bool,
    defect: Option<&'static str>,
    /// The catalog's facts: equal-area, acceptance of a rejection sampler, precision role.
    facts: hatbox::samplers::SamplerFacts,
    error: Option<String>,
}

#[derive(serde::Serialize)]
struct ParamRow {
    name: &'static str,
    /// It must be given; otherwise the sampler has a default, `value`.
    required: bool,
    /// The value it is listed at.
    value: f64,
    range: &'static str,
}

fn listing() -> Listing {
    let maps = hatbox::maps::catalog()
        .iter()
        .map(|m| MapRow {
            name: m.name(),
            summary: m.summary(),
            equal_area: m.is_equal_area(),
            aspect: m.aspect(),
        })
        .collect();
    let samplers = hatbox::samplers::catalog()
        .iter()
        .map(|e| {
            let params = e.listing_params();
            let mut row = SamplerRow {
                name: e.name,
                summary: e.summary,
                // The Sampler trait has both `sample_f32` and `sample_f64`: every sampler
                // exists in both.
                precisions: ["f32", "f64"],
                theta_max: params.theta_max,
                param: e.param.map(|p| ParamRow {
                    name: p.param.name(),
                    required: p.needs,
                    value: p.default,
                    range: p.param.range(),
                }),
                second_param: e.param.and_then(|p| {
                    p.second.map(|(q, value)| ParamRow {
                        name: q.name(),
                        required: p.needs,
                        value,
                        range: q.range(),
                    })
                }),
                target: None,
                true_density: None,
                uniforms: None,
                map: None,
                known_defect: false,
                defect: None,
                facts: e.facts,
                error: None,
            };
            match (e.build)(&params) {
                Ok(s) => {
                    let info = s.info();
                    row.target = Some(info.claims.name());
                    row.true_density = info.true_density.clone();
                    row.uniforms = Some(info.uniforms);
                    row.map = info.map;
                    row.known_defect = info.defect.is_some();
                    row.defect = info.defect;
                }
                Err(err) => row.error = Some(err.to_string()),
            }
            row
        })
        .collect();
    Listing {
        maps,
        samplers,
        targets: hatbox::targets::Target::NAMES.to_vec(),
        tests: tests(),
        scenes: hatbox::envmap::catalog::SCENES
            .iter()
            .map(|&(name, summary)| SceneRow { name, summary })
            .collect(),
        envmap_samplers: hatbox::envmap::catalog::samplers()
            .into_iter()
            .map(|(name, parametrization, defect, warp_ops)| EnvSamplerRow {
                name,
                parametrization,
                known_defect: defect.is_some(),
                defect,
                warp_ops,
            })
            .collect(),
    }
}

fn uniforms(u: Option<Uniforms>) -> String {
    match u {
        Some(Uniforms::Fixed(n)) => n.to_string(),
        Some(Uniforms::Expected(x)) => format!("{x:.3} (mean)"),
        None => "-".into(),
    }
}

pub fn run(args: &ListArgs) -> anyhow::Result<Outcome> {
    let l = listing();
    if args.json {
        say!("{}", serde_json::to_string_pretty(&l)?);
    } else {
        say!("Maps:");
        for m in &l.maps {
            say!("  {:<24} {}", m.name, m.summary);
        }
        say!(
            "\nSamplers (every one in f32 and f64; cones listed at theta_max = {LIST_THETA_MAX}, lobes at the parameter shown in their target):"
        );
        say!(
            "  {:<28} {:<10} {:<14} {:<16} {:<6} map",
            "name",
            "precisions",
            "uniforms",
            "target",
            "defect"
        );
        if l.samplers.is_empty() {
            say!("  (none in the catalog)");
        }
        for s in &l.samplers {
            if let Some(err) = &s.error {
                say!("  {:<28} error: {err}", s.name);
                continue;
            }
            say!(
                "  {:<28} {:<10} {:<14} {:<16} {:<6} {}",
                s.name,
                s.precisions.join(","),
                uniforms(s.uniforms),
                s.target.as_deref().unwrap_or("-"),
                if s.known_defect { "yes" } else { "no" },
                s.map.unwrap_or("-"),
            );
            if let Some(d) = &s.true_density {
                say!("  {:<28} true density: {d}", "");
            }
            if let Some(d) = s.defect {
                say!("  {:<28} models: {d}", "");
            }
        }
        say!("\nTargets: {}", l.targets.join(", "));
        say!("\nTests, as a suite's `tests` list names them (suites/README.md):");
        for t in &l.tests {
            say!("  {:<12} {}", t.kind, t.forms.join(", "));
        }
        say!("\nEnvironment-map scenes (the scenes of an envmap check):");
        for sc in &l.scenes {
            say!("  {:<20} {}", sc.name, sc.summary);
        }
        say!("\nEnvironment-map samplers:");
        for e in &l.envmap_samplers {
            say!(
                "  {:<32} map {:<24} {}",
                e.name,
                e.parametrization.unwrap_or("any"),
                e.warp_ops
            );
            if let Some(d) = e.defect {
                say!("  {:<32} models: {d}", "");
            }
        }
    }
    Ok(if l.samplers.iter().any(|s| s.error.is_some()) {
        Outcome::Fail
    } else {
        Outcome::Pass
    })
}
