//! The silo builder: a few numbers (bin width and height, flat bottom or
//! hopper, outlet, catch region, inserts, partitions, symmetry) expand into
//! the mesh outline, the walls, the outlet box and the fill body of a
//! scenario. Raw polygons stay available for any other shape.
//!
//! Coordinates: the outlet is centred on `x = 0` at `y = 0`; the bin rises
//! from `y = 0` (flat bottom) or from the top of the hopper. A whole model
//! spans `−half_width ≤ x ≤ half_width`; a half model (plane strain, a
//! symmetry line at `x = 0`) and an axisymmetric model (`x` = radius) span
//! `0 ≤ x ≤ half_width`. Below the outlet the mesh continues into a catch
//! region `|x| ≤ outlet` of depth `catch_depth`, where particles fall freely
//! and are removed in its lower two thirds (the discharge).
//!
//! A whole plane model may instead have several outlets, or one off the
//! axis (`outlets: [(centre: 0.48, half_width: 0.2)]`, listed from left to
//! right): each slot `|x − centre| ≤ half_width` in the floor (or, for one
//! outlet, at the foot of the hopper) has its own catch region below it,
//! its own sink and its own gate; the floor between two outlets is a wall
//! `floor{k}` (between outlets `k` and `k + 1`).

use mpm_core::Kinematics;
use ron::value::RawValue;

use crate::error::BuildError;
use crate::geometry_checks::{check_simple, Corners};
use crate::key_path;
use crate::law::WallLaw;
use crate::locate::{Key, KeyPath};
use crate::scenario::{
    BodySpec, InitialStress, MeshSpec, OutletSpec, Point, ShapeSpec, VelocitySpec, WallSpec,
};

pub use crate::scenario::{HopperSpec, SiloFill, SiloModel, SiloOutlet, SiloSpec};

/// What a silo expands into. Each wall and partition comes with the key
/// path of what makes it (`silo.wall` for the bin, `silo.inserts[k]`,
/// `silo.partitions[k]`, `silo.model` for a half model's symmetry line),
/// where its errors point.
pub struct Expanded<'a> {
    pub mesh: MeshSpec,
    /// Where each hole of `mesh` comes from (`silo.inserts[k]`).
    pub holes_at: Vec<KeyPath>,
    /// Every insert, on the axis or not: the fill covers them on purpose.
    pub voids: Vec<Vec<Point>>,
    pub walls: Vec<(WallSpec<'a>, KeyPath)>,
    pub partitions: Vec<(Vec<Point>, KeyPath)>,
    pub body: Option<BodySpec>,
    /// Each outlet's sink, from left to right.
    pub outlets: Vec<OutletSpec>,
    /// Each outlet's mouth and gate, in the same order.
    pub mouths: Vec<Mouth>,
}

/// An outlet's mouth, the segment `a → b` at the outlet level: where its
/// gate runs, and what closes the outlet in a quasi-static initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct Mouth {
    pub a: Point,
    pub b: Point,
    /// The outlet's centre and half-width (`x`, m).
    pub centre: f64,
    pub half_width: f64,
    /// The gate's switch times, if a gate closes the outlet at first
    /// ([`crate::gate::switch_times`]).
    pub gate: Option<Vec<f64>>,
}

/// The outlets' gates among `mouths`: each one's wall name
/// (`gate` for the first outlet's, `gate{k}` for outlet `k`'s), mouth and
/// switch times.
pub fn gates(mouths: &[Mouth]) -> impl Iterator<Item = (String, &Mouth, &[f64])> {
    mouths
        .iter()
        .enumerate()
        .filter_map(|(k, m)| m.gate.as_deref().map(|t| (crate::gate::gate_name(k), m, t)))
}

/// An outlet after the checks: its centre, half-width and gate's switch
/// times.
struct Slot {
    c: f64,
    b: f64,
    gate: Option<Vec<f64>>,
}

impl Slot {
    /// Its left and right edges, `c − b` and `c + b`.
    fn edges(&self) -> (f64, f64) {
        (self.c - self.b, self.c + self.b)
    }
}

/// The outlets of `s`, checked: `outlet` or `outlets` (not both, not
/// neither), each inside the bin, apart and from left to right; several
/// or an off-axis one only in a whole model, without a hopper for several.
fn slots(
    s: &SiloSpec,
    positive: impl Fn(KeyPath, f64) -> Result<(), BuildError>,
) -> Result<Vec<Slot>, BuildError> {
    let w = s.half_width;
    let silo_gate = || crate::gate::switch_times(s.gate.as_deref(), s.gate_open_at);
    let list = match (s.outlet, s.outlets.is_empty()) {
        (Some(_), false) => {
            return Err(BuildError::at(
                key_path!["silo", "outlets"],
                "silo.outlet and silo.outlets both given: write `outlet: b` for one central \
                 outlet, or list every outlet in `outlets`",
            ))
        }
        (None, true) => {
            return Err(BuildError::at(
                key_path!["silo", "outlet"],
                "the silo needs an outlet: `outlet: b` (half the slot's width, or the \
                 outlet's radius, m) for one central outlet, or `outlets: [(centre: …, \
                 half_width: …)]`",
            ))
        }
        (Some(b), true) => {
            if b >= w {
                return Err(BuildError::at(
                    key_path!["silo", "outlet"],
                    format!("silo.outlet ({b} m) must be smaller than half_width ({w} m)"),
                ));
            }
            return Ok(vec![Slot {
                c: 0.0,
                b,
                gate: silo_gate()?,
            }]);
        }
        (None, false) => &s.outlets,
    };
    let whole = s.model == SiloModel::Whole;
    if !whole && list.len() > 1 {
        return Err(BuildError::at(
            key_path!["silo", "outlets"],
            format!(
                "silo.outlets lists {} outlets, but the {} model has one outlet, centred on the \
                 axis: give it alone (or `outlet: b`); several outlets need a whole plane model \
                 (model: Whole)",
                list.len(),
                model_words(s.model)
            ),
        ));
    }
    if s.hopper.is_some() && list.len() > 1 {
        return Err(BuildError::at(
            key_path!["silo", "outlets"],
            "a hopper leads to one outlet: several outlets need a flat bottom (leave out \
             silo.hopper)",
        ));
    }
    let mut out: Vec<Slot> = Vec::with_capacity(list.len());
    for (k, o) in list.iter().enumerate() {
        let slot = listed_slot(s, k, o, out.last(), &positive)?;
        out.push(slot);
    }
    Ok(out)
}

/// Outlet `k` of `s.outlets`, `o`, checked: positive, centred on the axis
/// unless the model is whole, inside the bin and to the right of the one
/// `before` it.
fn listed_slot(
    s: &SiloSpec,
    k: usize,
    o: &SiloOutlet,
    before: Option<&Slot>,
    positive: impl Fn(KeyPath, f64) -> Result<(), BuildError>,
) -> Result<Slot, BuildError> {
    let w = s.half_width;
    let whole = s.model == SiloModel::Whole;
    let silo_gate = || crate::gate::switch_times(s.gate.as_deref(), s.gate_open_at);
    let at = key_path!["silo", "outlets", k];
    positive(at.join("half_width"), o.half_width)?;
    if !o.centre.is_finite() {
        return Err(BuildError::at(
            at.join("centre"),
            format!("{at}.centre must be a number (got {})", o.centre),
        ));
    }
    if !whole && o.centre != 0.0 {
        return Err(BuildError::at(
            at.join("centre"),
            format!(
                "{at}.centre is {} m, but the {} model has its outlet centred on the axis \
                 (centre: 0.0): an eccentric outlet needs a whole plane model (model: Whole)",
                o.centre,
                model_words(s.model)
            ),
        ));
    }
    let gate = match &o.gate {
        Some(g) => Some(crate::gate::schedule_times(g, &at.join("gate"))?),
        None => silo_gate()?,
    };
    let slot = Slot {
        c: o.centre,
        b: o.half_width,
        gate,
    };
    let (lo, hi) = slot.edges();
    let inside = if whole { lo > -w } else { true };
    if !(inside && hi < w) {
        return Err(BuildError::at(
            at.join("centre"),
            format!(
                "{at} spans x = {lo} … {hi} m, not inside the bin (its walls at x = ±{w} m): \
                 move it or make it narrower"
            ),
        ));
    }
    if let Some(before) = before {
        if lo <= before.edges().1 {
            return Err(BuildError::at(
                at.join("centre"),
                format!(
                    "{at} (x = {lo} … {hi} m) is not to the right of silo.outlets[{}] \
                     (up to x = {} m): list the outlets from left to right, apart",
                    k - 1,
                    before.edges().1
                ),
            ));
        }
    }
    Ok(slot)
}

/// What an error calls a model that has one central outlet.
fn model_words(m: SiloModel) -> &'static str {
    match m {
        SiloModel::Half => "half (symmetric about x = 0)",
        SiloModel::Axisymmetric => "axisymmetric",
        SiloModel::Whole => "whole",
    }
}

/// Check and expand a silo description; `wall_friction_angle` is the one
/// the wall law reports (°), for a `Janssen` fill that does not give it.
/// (The caller has checked that the model matches the kinematics `K`.)
pub fn expand<'a, K: Kinematics>(
    s: &SiloSpec<'a>,
    wall_friction_angle: Option<f64>,
) -> Result<Expanded<'a>, BuildError> {
    let (slots, transition) = checked_sizes(s)?;
    let (w, d, h) = (s.half_width, s.catch_depth, s.height);
    let half = s.model != SiloModel::Whole;
    // The outer edges of the outlets: the bottom or hopper runs from them
    // to the walls.
    let (lo, hi) = (slots[0].edges().0, slots[slots.len() - 1].edges().1);

    // The outline, counter-clockwise from the last outlet's catch region's
    // bottom: up the right wall, down the left one (or the axis), round
    // each outlet's catch region from left to right.
    let mut right = vec![(hi, -d), (hi, 0.0)];
    right.push((w, transition));
    right.push((w, h));
    let outline: Vec<Point> = if half {
        let mut o = vec![(0.0, -d)];
        o.extend(right.iter().copied());
        o.push((0.0, h));
        o
    } else {
        let mut o = right.clone();
        o.extend([(-w, h), (-w, transition), (lo, 0.0), (lo, -d)]);
        for pair in slots.windows(2) {
            let (a, b) = (pair[0].edges().1, pair[1].edges().0);
            o.extend([(a, -d), (a, 0.0), (b, 0.0), (b, -d)]);
        }
        o
    };
    let (outline, holes, holes_at) = with_inserts(s, outline)?;

    // Walls: the bin (from the outlet's edge over the bottom or hopper up
    // the vertical wall), on both sides of a whole model.
    let bin = right[1..].to_vec();
    let bins = if half {
        vec![bin]
    } else {
        vec![vec![(lo, 0.0), (-w, transition), (-w, h)], bin]
    };
    let mut e = finish::<K>(
        s,
        Shape {
            outline,
            holes,
            bin_walls: bins,
            slots,
            transition,
        },
        wall_friction_angle,
    )?;
    e.holes_at = holes_at;
    Ok(e)
}

/// The sizes of `s` checked (positive, the hopper and the fill below the
/// walls' top): its outlets ([`slots`]) and the transition's height (0
/// for a flat bottom).
fn checked_sizes(s: &SiloSpec) -> Result<(Vec<Slot>, f64), BuildError> {
    let positive_at = |path: KeyPath, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(BuildError::at(
                path.clone(),
                format!("{path} must be positive (got {v} m)"),
            ))
        }
    };
    let positive = |keys: &[&'static str], v: f64| {
        positive_at(
            KeyPath::new(
                std::iter::once("silo")
                    .chain(keys.iter().copied())
                    .map(Key::from),
            ),
            v,
        )
    };
    positive(&["half_width"], s.half_width)?;
    positive(&["height"], s.height)?;
    if let Some(b) = s.outlet {
        positive(&["outlet"], b)?;
    }
    positive(&["catch_depth"], s.catch_depth)?;
    positive(&["size"], s.size)?;
    if let Some(fill) = &s.fill {
        positive(&["fill", "height"], fill.height)?;
    }
    let slots = slots(s, positive_at)?;
    let transition = match s.hopper {
        None => 0.0,
        Some(h) => {
            positive(&["hopper", "height"], h.height)?;
            if h.height >= s.height {
                return Err(BuildError::at(
                    key_path!["silo", "hopper", "height"],
                    "silo.hopper.height must be below the walls' top (silo.height)",
                ));
            }
            h.height
        }
    };
    if let Some(fill) = s.fill.as_ref().filter(|f| f.height > s.height) {
        return Err(BuildError::at(
            key_path!["silo", "fill", "height"],
            format!(
                "silo.fill.height ({} m) is above the walls' top ({} m)",
                fill.height, s.height
            ),
        ));
    }
    Ok((slots, transition))
}

/// The inserts of `s` checked and put in the mesh: holes (with where
/// each comes from), or notches in `outline` where they stand on the axis
/// of a half model.
#[allow(clippy::type_complexity)]
fn with_inserts(
    s: &SiloSpec,
    mut outline: Vec<Point>,
) -> Result<(Vec<Point>, Vec<Vec<Point>>, Vec<KeyPath>), BuildError> {
    let half = s.model != SiloModel::Whole;
    let mut holes = Vec::new();
    let mut holes_at = Vec::new();
    for (k, ins) in s.inserts.iter().enumerate() {
        let at = key_path!["silo", "inserts", k];
        let refuse = |m: &str| BuildError::at(at.clone(), format!("silo.inserts[{k}]: {m}"));
        if ins.len() < 3 {
            return Err(refuse("an insert needs at least three points"));
        }
        if let Some(i) = ins
            .iter()
            .position(|p| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(refuse(&format!(
                "point {i} ({}, {}) is not a finite number",
                ins[i].0, ins[i].1
            )));
        }
        check_simple(ins, &at, &format!("silo.inserts[{k}]"), Corners::Numbered)?;
        let on_axis: Vec<usize> = (0..ins.len()).filter(|&i| ins[i].0.abs() < 1e-12).collect();
        if on_axis.is_empty() {
            holes.push(ins.clone());
            holes_at.push(at.clone());
        } else if half && on_axis.len() == 2 {
            outline = notch(&outline, ins).ok_or_else(|| {
                refuse("an insert on the axis must have exactly one edge on x = 0, inside the bin")
            })?;
        } else {
            return Err(refuse(
                "an insert may touch x = 0 only in a half or axisymmetric model, with one edge on the axis",
            ));
        }
    }
    Ok((outline, holes, holes_at))
}

/// The faces of an insert that stands on the axis: its points from the
/// upper axis point round to the lower one, not across the axis edge.
/// `None` unless exactly one edge lies on `x = 0`.
fn off_axis_path(insert: &[Point]) -> Option<Vec<Point>> {
    let n = insert.len();
    let axis: Vec<usize> = (0..n).filter(|&i| insert[i].0.abs() < 1e-12).collect();
    if axis.len() != 2 {
        return None;
    }
    let (i0, i1) = (axis[0], axis[1]);
    if (i1 + 1) % n != i0 && (i0 + 1) % n != i1 {
        return None; // the two axis points are not one edge
    }
    let (lo, hi) = if insert[i0].1 < insert[i1].1 {
        (i0, i1)
    } else {
        (i1, i0)
    };
    let step = if (hi + 1) % n == lo { n - 1 } else { 1 };
    let mut around = Vec::new();
    let mut i = hi;
    loop {
        around.push(insert[i]);
        if i == lo {
            break;
        }
        i = (i + step) % n;
    }
    Some(around)
}

/// Put an insert standing on the axis into the outline of a half model:
/// the outline runs up the axis (`x = 0`) from its bottom to its top; the
/// insert's edge on the axis replaces that stretch by the rest of the
/// insert.
fn notch(outline: &[Point], insert: &[Point]) -> Option<Vec<Point>> {
    let around = off_axis_path(insert)?;
    let (lo_y, hi_y) = (around[around.len() - 1].1, around[0].1);
    // The outline of a half model ends with (0, top) and starts with
    // (0, bottom): the axis runs from the last point back to the first,
    // downwards. Insert the notch (from high to low) there.
    let (bottom, top) = (outline[0].1, outline[outline.len() - 1].1);
    if !(lo_y > bottom && hi_y < top) {
        return None;
    }
    let mut o = outline.to_vec();
    o.extend(around);
    Some(o)
}

/// The shape [`expand`] made of a silo, for [`finish`].
struct Shape {
    outline: Vec<Point>,
    holes: Vec<Vec<Point>>,
    bin_walls: Vec<Vec<Point>>,
    slots: Vec<Slot>,
    transition: f64,
}

/// The walls, partitions, fill body, mouths and sinks of a silo of
/// shape `shape`.
fn finish<'a, K: Kinematics>(
    s: &SiloSpec<'a>,
    shape: Shape,
    wall_friction_angle: Option<f64>,
) -> Result<Expanded<'a>, BuildError> {
    let Shape {
        outline,
        holes,
        bin_walls,
        slots,
        transition,
    } = shape;
    let half = s.model != SiloModel::Whole;
    let (walls, partitions) = silo_walls(s, bin_walls, &slots)?;
    let body = s.fill.as_ref().map(|fill| {
        let edges = (slots[0].edges().0, slots[slots.len() - 1].edges().1);
        fill_body::<K>(s, fill, half, edges, transition, wall_friction_angle)
    });
    let (mouths, outlets) = mouths_and_sinks(s, slots);
    Ok(Expanded {
        holes_at: Vec::new(),
        voids: s.inserts.clone(),
        mesh: MeshSpec::Polygon {
            outline,
            holes,
            constraints: mouths.iter().map(|m| vec![m.a, m.b]).collect(),
            size: s.size,
            min_angle: s.min_angle,
            even_boundary: s.even_boundary,
        },
        walls,
        partitions,
        body,
        outlets,
        mouths,
    })
}

/// The walls of a silo, each with the key path of what makes it: the bin
/// (`bin_walls`), the floor between two outlets, the inserts, the
/// partitions and a half model's symmetry line; and the partitions.
#[allow(clippy::type_complexity)]
fn silo_walls<'a>(
    s: &SiloSpec<'a>,
    bin_walls: Vec<Vec<Point>>,
    slots: &[Slot],
) -> Result<(Vec<(WallSpec<'a>, KeyPath)>, Vec<(Vec<Point>, KeyPath)>), BuildError> {
    let half = s.model != SiloModel::Whole;
    // A half plane model is cut at a symmetry line; an axisymmetric one
    // at the axis, which the kinematics hold.
    let cut_at_symmetry_line = s.model == SiloModel::Half;
    let (d, h) = (s.catch_depth, s.height);
    let wall = |name: String, path: Vec<Point>, law: WallLaw<'a>| WallSpec {
        name,
        path,
        law,
        open_at: None,
    };
    let mut walls: Vec<(WallSpec, KeyPath)> = bin_walls
        .into_iter()
        .enumerate()
        .map(|(i, path)| {
            let name = if half {
                "bin"
            } else if i == 0 {
                "left"
            } else {
                "right"
            };
            (
                wall(name.into(), path, s.wall.clone()),
                key_path!["silo", "wall"],
            )
        })
        .collect();
    // The floor between two outlets.
    for (k, pair) in slots.windows(2).enumerate() {
        let path = vec![(pair[0].edges().1, 0.0), (pair[1].edges().0, 0.0)];
        walls.push((
            wall(format!("floor{k}"), path, s.wall.clone()),
            key_path!["silo", "outlets", k + 1],
        ));
    }
    for (k, ins) in s.inserts.iter().enumerate() {
        let at = key_path!["silo", "inserts", k];
        let path = if ins.iter().any(|p| p.0.abs() < 1e-12) {
            off_axis_path(ins).ok_or_else(|| {
                BuildError::at(
                    at.clone(),
                    format!("silo.inserts[{k}]: one edge must lie on x = 0"),
                )
            })?
        } else {
            let mut closed = ins.clone();
            closed.push(ins[0]);
            closed
        };
        walls.push((wall(format!("insert{k}"), path, s.wall.clone()), at));
    }
    let partitions: Vec<(Vec<Point>, KeyPath)> = s
        .partitions
        .iter()
        .enumerate()
        .map(|(k, part)| (part.clone(), key_path!["silo", "partitions", k]))
        .collect();
    for (k, (part, at)) in partitions.iter().enumerate() {
        walls.push((
            wall(format!("partition{k}"), part.clone(), s.wall.clone()),
            at.clone(),
        ));
    }
    if cut_at_symmetry_line {
        // The symmetry line, from the top down, round the inserts that
        // stand on it (their axis edges are not on the mesh boundary).
        for (i, (top, bottom)) in axis_stretches(&s.inserts, h, -d).into_iter().enumerate() {
            let name = if i == 0 {
                "symmetry".to_string()
            } else {
                format!("symmetry{i}")
            };
            walls.push((
                wall(
                    name,
                    vec![(0.0, top), (0.0, bottom)],
                    WallLaw::Ron(symmetry_law()),
                ),
                key_path!["silo", "model"],
            ));
        }
    }
    Ok((walls, partitions))
}

/// Each outlet's mouth (from the axis in a half or axisymmetric model)
/// and sink, from left to right.
fn mouths_and_sinks(s: &SiloSpec, slots: Vec<Slot>) -> (Vec<Mouth>, Vec<OutletSpec>) {
    let half = s.model != SiloModel::Whole;
    let cut_at_symmetry_line = s.model == SiloModel::Half;
    let d = s.catch_depth;
    slots
        .into_iter()
        .map(|slot| {
            let (lo, hi) = slot.edges();
            let x0 = if half { 0.0 } else { lo };
            let sink = OutletSpec {
                min: (x0 - 1e-9, -d - 1e-9),
                max: (hi + 1e-9, -d / 3.0),
                flow_window: s.flow_window,
                mean_over: s.mean_over,
                symmetry_factor: if cut_at_symmetry_line { 2.0 } else { 1.0 },
                // The slot's whole width (plane), or the outlet's radius.
                opening: Some(if s.model == SiloModel::Axisymmetric {
                    slot.b
                } else {
                    2.0 * slot.b
                }),
                // The whole catch region, from the outlet level down.
                catch: Some(((x0 - 1e-9, -d - 1e-9), (hi + 1e-9, 0.0))),
            };
            let mouth = Mouth {
                a: (x0, 0.0),
                b: (hi, 0.0),
                centre: slot.c,
                half_width: slot.b,
                gate: slot.gate,
            };
            (mouth, sink)
        })
        .unzip()
}

/// The stretches `(top, bottom)` of the axis `x = 0` from `top` down to
/// `bottom` that the inserts standing on it (an edge on `x = 0`) leave
/// free, from the top down.
fn axis_stretches(inserts: &[Vec<Point>], top: f64, bottom: f64) -> Vec<(f64, f64)> {
    let mut cuts: Vec<(f64, f64)> = inserts
        .iter()
        .filter_map(|ins| {
            let ys: Vec<f64> = ins
                .iter()
                .filter(|p| p.0.abs() < 1e-12)
                .map(|p| p.1)
                .collect();
            (ys.len() == 2).then(|| (ys[0].max(ys[1]), ys[0].min(ys[1])))
        })
        .collect();
    cuts.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = Vec::new();
    let mut from = top;
    for (hi, lo) in cuts {
        if hi < from {
            out.push((from, hi));
        }
        from = from.min(lo);
    }
    if bottom < from {
        out.push((from, bottom));
    }
    out
}

/// The law of the symmetry line of a half model: the registry's
/// `Symmetry` (bilateral free slip), written by no scenario.
fn symmetry_law() -> &'static RawValue {
    RawValue::from_ron("Symmetry").expect("`Symmetry` is valid RON")
}

/// The fill body: the bin below the fill level (the hopper's slopes if
/// any), the whole width or its right half
/// ([`mpm_core::silo_geometry::SiloSection::fill_outline`]).
fn fill_body<K: Kinematics>(
    s: &SiloSpec,
    fill: &SiloFill,
    half: bool,
    outlet_edges: (f64, f64),
    transition: f64,
    wall_friction_angle: Option<f64>,
) -> BodySpec {
    let section = mpm_core::silo_geometry::SiloSection {
        half_width: s.half_width,
        outlet_edges,
        transition,
    };
    let shape: Vec<Point> = section
        .fill_outline(fill.height, half)
        .iter()
        .map(|p| (p.x, p.y))
        .collect();
    BodySpec {
        material: fill.material.clone(),
        shape: ShapeSpec::Polygon(shape),
        fill: fill.fill,
        velocity: VelocitySpec::Rest,
        layers: fill.layers,
        stress: janssen_from_silo::<K>(s, fill, wall_friction_angle),
    }
}

/// The fill's initial stress, with a `Janssen` state's missing wall
/// friction and hydraulic radius taken from the silo: the friction angle
/// the wall law reports (`Rough` 89°, `Smooth` 0°, a Coulomb law its
/// `friction_angle`; [`mpm_contact::params`]) and `R = w` (plane) or `w/2`
/// (axisymmetric) for the bin's half-width (radius) `w`.
fn janssen_from_silo<K: Kinematics>(
    s: &SiloSpec,
    fill: &SiloFill,
    law_friction: Option<f64>,
) -> InitialStress {
    match fill.stress {
        InitialStress::Janssen {
            k0,
            friction_angle,
            wall_friction_angle,
            hydraulic_radius,
            ..
        } => {
            let r = K::hydraulic_radius(s.half_width);
            InitialStress::Janssen {
                k0,
                friction_angle,
                wall_friction_angle: wall_friction_angle.or(law_friction),
                hydraulic_radius: hydraulic_radius.or(Some(r)),
                centre: 0.0,
            }
        }
        other => other,
    }
}
