//! The Mitsuba 3 scene reader (`.xml`; Mitsuba 3 documentation, *Scene format* and the plugin
//! reference). XML by `roxmltree`; every element's place is its start tag's line and column.
//!
//! Understood, with their needs:
//! - `<emitter type="envmap">` (`filename`): the image, in Mitsuba's latitude-longitude layout;
//!   `type="spot"` (`cutoff_angle`, degrees, default 20): the cone; an `area` emitter inside a
//!   `<shape type="sphere">` (`radius` default 1, `center`, `to_world`): its subtended cone.
//! - `<bsdf>` `roughconductor`, `roughdielectric`, `roughplastic` (`alpha` default 0.1, or
//!   `alpha_u` / `alpha_v`; `distribution` default `beckmann`): GGX at alpha when the
//!   distribution is `ggx` (Mitsuba 3 samples the visible normals by default,
//!   `sample_visible = true`); `diffuse` and `roughplastic`'s base: the cosine hemisphere;
//!   `twosided`, `mask`, `bumpmap`, `normalmap`, `blendbsdf`: their nested BSDFs.
//! - `<medium>` with `<phase type="hg">` (`g`, default 0.8): Henyey-Greenstein.
//! - `<sensor>`'s `to_world`: the camera; `<include filename>`: the file, resolved against the
//!   including file's directory; `<default name value>`: `$name` substitution.
//!
//! Other plugins are listed as not tested; a tag that is not part of the format is an error.

use super::transform::Transform;
use super::{read_text, NeedKind, SceneFacts, Source, Viewpoint};
use crate::error::HatboxError;
use roxmltree::{Document, Node};
use std::collections::BTreeMap;
use std::path::Path;

/// Tags of Mitsuba 3's scene format that the reader walks past (they sample no direction, or
/// are values read by their parent).
pub const PASSIVE_TAGS: [&str; 17] = [
    "integrator",
    "film",
    "sampler",
    "rfilter",
    "texture",
    "spectrum",
    "rgb",
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "transform",
    "ref",
    "volume",
    "default",
];

/// Reads a Mitsuba 3 scene.
pub fn load(path: &Path) -> Result<SceneFacts, HatboxError> {
    let mut r = Reader {
        facts: SceneFacts::new(path),
        defaults: BTreeMap::new(),
    };
    r.file(path, None, 0)?;
    Ok(r.facts)
}

struct Reader {
    facts: SceneFacts,
    defaults: BTreeMap<String, String>,
}

/// One file's document and name, to place its elements.
struct At<'a, 'i> {
    doc: &'a Document<'i>,
    file: &'a Path,
}

impl At<'_, '_> {
    fn of(&self, n: Node) -> Source {
        let p = self.doc.text_pos_at(n.range().start);
        Source {
            file: self.file.to_path_buf(),
            line: p.row as usize,
            column: p.col as usize,
        }
    }
}

impl Reader {
    fn file(
        &mut self,
        path: &Path,
        from: Option<&Source>,
        depth: usize,
    ) -> Result<(), HatboxError> {
        super::check_include_depth(depth, from)?;
        let text = read_text(path, from)?;
        let doc = Document::parse(&text).map_err(|e| {
            let p = e.pos();
            HatboxError::input(
                path,
                format!("line {}, column {}", p.row, p.col),
                format!("not well-formed XML: {e}"),
            )
        })?;
        let at = At {
            doc: &doc,
            file: path,
        };
        let root = doc.root_element();
        if root.tag_name().name() != "scene" {
            return Err(at.of(root).error(format!(
                "expected a <scene> root element, got <{}>",
                root.tag_name().name()
            )));
        }
        for n in root.children().filter(Node::is_element) {
            self.object(n, &at, depth)?;
        }
        Ok(())
    }

    /// An attribute with `$name` defaults substituted.
    fn attr(&self, n: Node, name: &str) -> Option<String> {
        let v = n.attribute(name)?;
        let mut s = v.to_string();
        for (k, d) in &self.defaults {
            s = s.replace(&format!("${k}"), d);
        }
        Some(s)
    }

    fn object(&mut self, n: Node, at: &At, depth: usize) -> Result<(), HatboxError> {
        let tag = n.tag_name().name();
        let ty = self.attr(n, "type").unwrap_or_default();
        let here = at.of(n);
        match tag {
            "default" => {
                if let (Some(k), Some(v)) = (n.attribute("name"), n.attribute("value")) {
                    self.defaults.insert(k.to_string(), v.to_string());
                }
            }
            "include" => {
                let f = self
                    .attr(n, "filename")
                    .ok_or_else(|| here.error("<include> has no filename"))?;
                let path = super::pbrt::resolve(at.file, &f);
                self.file(&path, Some(&here), depth + 1)?;
            }
            "sensor" => {
                let m = self.to_world(n, at)?;
                self.facts.viewpoints.push(Viewpoint {
                    point: m.point([0.0; 3]),
                    what: "camera".into(),
                    light: None,
                    source: here,
                });
            }
            "emitter" => self.emitter(n, &ty, at)?,
            "shape" => self.shape(n, &ty, at)?,
            "bsdf" => self.bsdf(n, &ty, at)?,
            "medium" => self.medium(n, at)?,
            "phase" => self.phase(n, &ty, at)?,
            _ if PASSIVE_TAGS.contains(&tag) => {}
            _ => {
                return Err(here.error(format!(
                    "unknown tag <{tag}>; expected one of sensor, emitter, shape, bsdf, medium, phase, include, {}",
                    PASSIVE_TAGS.join(", ")
                )))
            }
        }
        Ok(())
    }

    /// The `<float name=NAME value=...>` child's value.
    fn float(&self, n: Node, name: &str, at: &At) -> Result<Option<(f64, Source)>, HatboxError> {
        let Some(c) = child(n, "float", name) else {
            return Ok(None);
        };
        let s = at.of(c);
        let v = self.attr(c, "value").unwrap_or_default();
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(|x| Some((x, s.clone())))
            .ok_or_else(|| {
                s.error(format!(
                    "<float name=\"{name}\">: '{v}' is not a finite number"
                ))
            })
    }

    fn string(&self, n: Node, name: &str) -> Option<String> {
        child(n, "string", name).and_then(|c| self.attr(c, "value"))
    }

    /// Three numbers: `x`, `y`, `z` attributes, or `value="x, y, z"` (or one number for all).
    fn triple(&self, n: Node, at: &At, default: f64) -> Result<[f64; 3], HatboxError> {
        let bad = |v: &str| at.of(n).error(format!("'{v}' is not a number"));
        if let Some(v) = self.attr(n, "value") {
            let parts: Vec<&str> = v
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|s| !s.is_empty())
                .collect();
            let nums: Result<Vec<f64>, _> = parts
                .iter()
                .map(|p| p.parse::<f64>().map_err(|_| bad(p)))
                .collect();
            return match nums?.as_slice() {
                [x] => Ok([*x; 3]),
                [x, y, z] => Ok([*x, *y, *z]),
                _ => Err(at
                    .of(n)
                    .error(format!("expected 1 or 3 numbers, got '{v}'"))),
            };
        }
        let mut out = [default; 3];
        for (k, o) in ["x", "y", "z"].iter().zip(out.iter_mut()) {
            if let Some(v) = self.attr(n, k) {
                *o = v.trim().parse().map_err(|_| bad(&v))?;
            }
        }
        Ok(out)
    }

    /// The `<transform name="to_world">` child as a matrix: each of its children applied after
    /// the ones before it.
    fn to_world(&self, n: Node, at: &At) -> Result<Transform, HatboxError> {
        let mut m = Transform::identity();
        let Some(t) = child(n, "transform", "to_world") else {
            return Ok(m);
        };
        for op in t.children().filter(Node::is_element) {
            let step = match op.tag_name().name() {
                "translate" => Transform::translate(self.triple(op, at, 0.0)?),
                "scale" => Transform::scale(self.triple(op, at, 1.0)?),
                "rotate" => {
                    let axis = self.triple(op, at, 0.0)?;
                    let angle = self.attr(op, "angle").unwrap_or_default();
                    let a = angle.parse::<f64>().map_err(|_| at.of(op).error(format!("angle '{angle}' is not a number")))?;
                    Transform::rotate(a, axis)
                }
                "lookat" => {
                    let p = |k: &str| -> Result<[f64; 3], HatboxError> {
                        let v = self.attr(op, k).unwrap_or_else(|| if k == "up" { "0,1,0".into() } else { "0,0,0".into() });
                        let nums: Vec<f64> = v.split(',').filter_map(|s| s.trim().parse().ok()).collect();
                        <[f64; 3]>::try_from(nums.as_slice()).map_err(|_| at.of(op).error(format!("{k}='{v}': expected x, y, z")))
                    };
                    let (o, target, up) = (p("origin")?, p("target")?, p("up")?);
                    Transform::look_at(o, target, up)
                        .and_then(|c| c.inverse())
                        .ok_or_else(|| at.of(op).error("lookat: origin equals target, or up is parallel to the view"))?
                }
                "matrix" => {
                    let v = self.attr(op, "value").unwrap_or_default();
                    let nums: Vec<f64> = v.split(|c: char| c == ',' || c.is_whitespace()).filter(|s| !s.is_empty()).filter_map(|s| s.parse().ok()).collect();
                    let arr = <[f64; 16]>::try_from(nums.as_slice()).map_err(|_| at.of(op).error("matrix: expected 16 numbers"))?;
                    // Mitsuba lists the matrix row by row.
                    let mut t = Transform::identity();
                    for (k, x) in arr.iter().enumerate() {
                        t.m[k / 4][k % 4] = *x;
                    }
                    t
                }
                other => return Err(at.of(op).error(format!("unknown transform <{other}>; expected translate, scale, rotate, lookat or matrix"))),
            };
            m = step.then_local(&m);
        }
        Ok(m)
    }

    fn emitter(&mut self, n: Node, ty: &str, at: &At) -> Result<(), HatboxError> {
        let here = at.of(n);
        let construct = format!("<emitter type=\"{ty}\">");
        match ty {
            "envmap" => {
                let name = self
                    .string(n, "filename")
                    .ok_or_else(|| here.error("<emitter type=\"envmap\"> has no filename"))?;
                let s = child(n, "string", "filename").map_or(here.clone(), |c| at.of(c));
                self.facts.need(
                    NeedKind::Envmap {
                        image: super::pbrt::resolve(at.file, &name),
                        layout: super::ImageLayout::LatLong,
                    },
                    &s,
                );
            }
            "spot" => {
                let (deg, s) = self.float(n, "cutoff_angle", at)?.unwrap_or((20.0, here));
                let theta_max = deg.to_radians();
                if theta_max > 0.0 && theta_max <= std::f64::consts::PI {
                    self.facts.need(NeedKind::Spot { theta_max }, &s);
                } else {
                    self.facts.skip(
                        construct,
                        format!("cutoff_angle {deg} is not in (0, 180] degrees"),
                        &s,
                    );
                }
            }
            "area" => self.facts.skip(
                construct,
                "an area emitter outside a shape emits nothing",
                &here,
            ),
            "point" | "directional" | "projector" | "spot_delta" => self.facts.skip(
                construct,
                "a delta light: sampling it draws no direction from a distribution",
                &here,
            ),
            _ => self.facts.skip(
                construct,
                "hatbox has no check of this emitter's sampling",
                &here,
            ),
        }
        Ok(())
    }

    fn shape(&mut self, n: Node, ty: &str, at: &At) -> Result<(), HatboxError> {
        let here = at.of(n);
        let mut m = self.to_world(n, at)?;
        let mut radius = 1.0;
        if ty == "sphere" {
            radius = self.float(n, "radius", at)?.map_or(1.0, |r| r.0);
            if let Some(c) = child(n, "point", "center") {
                m = m.then_local(&Transform::translate(self.triple(c, at, 0.0)?));
            }
        }
        let mut light = None;
        for c in n.children().filter(Node::is_element) {
            match c.tag_name().name() {
                "emitter" if self.attr(c, "type").as_deref() == Some("area") => {
                    let s = at.of(c);
                    if ty != "sphere" {
                        self.facts.skip(
                            format!("area emitter on <shape type=\"{ty}\">"),
                            "only a sphere's subtended cone is tested",
                            &s,
                        );
                        continue;
                    }
                    match m.uniform_scale() {
                        Some(k) if radius > 0.0 => {
                            light = Some(self.facts.needs.len());
                            self.facts.need(NeedKind::SphereLight { center: m.point([0.0; 3]), radius: radius * k }, &s);
                        }
                        _ => self.facts.skip("area emitter on <shape type=\"sphere\">", "the sphere is scaled unequally or has no positive radius: not a sphere's cone", &s),
                    }
                }
                "bsdf" | "medium" | "emitter" => self.object(c, at, 0)?,
                _ => {}
            }
        }
        if matches!(ty, "sphere" | "rectangle" | "disk" | "cube" | "cylinder") {
            self.facts.viewpoints.push(Viewpoint {
                point: m.point([0.0; 3]),
                what: ty.to_string(),
                light,
                source: here,
            });
        }
        Ok(())
    }

    fn bsdf(&mut self, n: Node, ty: &str, at: &At) -> Result<(), HatboxError> {
        let here = at.of(n);
        let construct = format!("<bsdf type=\"{ty}\">");
        match ty {
            "diffuse" => self.facts.need(NeedKind::Diffuse, &here),
            "roughconductor" | "roughdielectric" | "roughplastic" => {
                self.rough(n, ty, at)?;
                if ty == "roughplastic" {
                    self.facts.need(NeedKind::Diffuse, &here);
                }
            }
            "twosided" | "mask" | "bumpmap" | "normalmap" | "blendbsdf" => {
                for c in n
                    .children()
                    .filter(|c| c.is_element() && c.tag_name().name() == "bsdf")
                {
                    let t = self.attr(c, "type").unwrap_or_default();
                    self.bsdf(c, &t, at)?;
                }
            }
            "conductor" | "dielectric" | "thindielectric" | "plastic" => {
                self.facts
                    .skip(construct, "a smooth (specular) BSDF samples no lobe", &here)
            }
            _ => self.facts.skip(
                construct,
                "hatbox has no sampler of this BSDF's lobes",
                &here,
            ),
        }
        Ok(())
    }

    /// GGX at the BSDF's alpha, when its distribution is `ggx` (Mitsuba 3's default is
    /// `beckmann`, for which hatbox has no sampler).
    fn rough(&mut self, n: Node, ty: &str, at: &At) -> Result<(), HatboxError> {
        let here = at.of(n);
        let construct = format!("<bsdf type=\"{ty}\">");
        let dist = self
            .string(n, "distribution")
            .unwrap_or_else(|| "beckmann".into());
        if dist != "ggx" {
            self.facts.skip(
                construct,
                format!("the {dist} microfacet distribution: hatbox samples GGX only"),
                &here,
            );
            return Ok(());
        }
        for k in ["alpha", "alpha_u", "alpha_v"] {
            if let Some(t) = n.children().find(|c| {
                c.is_element() && c.tag_name().name() == "texture" && c.attribute("name") == Some(k)
            }) {
                self.facts.skip(
                    construct,
                    "the roughness is a texture: the planner tests numbers only",
                    &at.of(t),
                );
                return Ok(());
            }
        }
        let alpha = self.float(n, "alpha", at)?;
        let u = self.float(n, "alpha_u", at)?.or_else(|| alpha.clone());
        let v = self.float(n, "alpha_v", at)?.or_else(|| alpha.clone());
        let cite = u.as_ref().map_or(here, |x| x.1.clone());
        let (au, av) = (u.map_or(0.1, |x| x.0), v.map_or(0.1, |x| x.0));
        if au != av {
            self.facts.skip(construct, format!("anisotropic GGX (alpha_u = {au}, alpha_v = {av}): hatbox's GGX samplers are isotropic"), &cite);
        } else if !(1e-6..=100.0).contains(&au) {
            self.facts.skip(
                construct,
                format!("alpha = {au} is outside [1e-6, 100], the GGX samplers' range"),
                &cite,
            );
        } else {
            self.facts.need(NeedKind::Ggx { alpha: au }, &cite);
        }
        Ok(())
    }

    fn medium(&mut self, n: Node, at: &At) -> Result<(), HatboxError> {
        match n
            .children()
            .find(|c| c.is_element() && c.tag_name().name() == "phase")
        {
            Some(p) => {
                let t = self.attr(p, "type").unwrap_or_default();
                self.phase(p, &t, at)
            }
            None => {
                self.facts.skip("<medium> (isotropic phase)", "the isotropic phase function samples the sphere uniformly, which is not tested here", &at.of(n));
                Ok(())
            }
        }
    }

    fn phase(&mut self, n: Node, ty: &str, at: &At) -> Result<(), HatboxError> {
        let here = at.of(n);
        if ty != "hg" {
            self.facts.skip(
                format!("<phase type=\"{ty}\">"),
                "only the Henyey-Greenstein phase function is tested",
                &here,
            );
            return Ok(());
        }
        let (g, s) = self.float(n, "g", at)?.unwrap_or((0.8, here));
        if g.abs() < 1.0 {
            self.facts.need(NeedKind::HenyeyGreenstein { g }, &s);
        } else {
            self.facts.skip(
                "<phase type=\"hg\">",
                format!("g = {g} is outside (-1, 1)"),
                &s,
            );
        }
        Ok(())
    }
}

/// The child `<tag name="name">` of `n`.
fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str, name: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag && c.attribute("name") == Some(name))
}
