//! The mesh of a scene: a structured box, a Gmsh file or a meshed polygon
//! whose walls and partitions become mesh edges, then split along each
//! partition so that it has a boundary on both faces. What the scenario
//! draws is checked first, in its own words and at its own keys (a wall or
//! partition of fewer than two points, an outline or hole that crosses
//! itself, a box or cell count that cannot be meshed); what the mesher
//! still refuses is named after the scenario's part, not the mesher's
//! (`mesh.holes[1]`, `silo.inserts[0]`, `walls[2] \`side\``, not `hole 1`
//! or `constraint 4`; docs/architecture.md, "Errors").

use std::path::Path;

use mpm_mesh::polygon::{mesh_polygon, MeshOptions, PolygonDomain, MAX_ESTIMATED_CELLS};
use mpm_mesh::structured::{rectangle, Diagonal};
use mpm_mesh::{DomainPart, MeshError, Polyline, TriMesh, Vec2};

use crate::coords::{points, tolerance};
use crate::error::BuildError;
use crate::geometry_checks::{check_simple, short, Corners};
use crate::locate::KeyPath;
use crate::scenario::{DiagonalKind, ElementKind, MeshSpec, Point, WallEndsKind};
use crate::scene::{wall_name, Scene};

/// The scene's mesh, split along its partitions, and at its walls' ends
/// with `wall_ends: Split` (on triangles; a grid's nodes are its own).
/// `on_axis` tells a point on the axis of symmetry, which holds a wall's
/// end there as a wall would.
pub(crate) fn build_mesh(
    scene: &Scene,
    base: &Path,
    wall_ends: WallEndsKind,
    on_axis: fn(Vec2, f64) -> bool,
) -> Result<TriMesh, BuildError> {
    // Before meshing, where a wall or partition would be an anonymous
    // constraint of the mesher.
    for (p, at) in &scene.partitions {
        check_line(p, at, &at.to_string(), "a partition")?;
    }
    for (w, at) in &scene.walls {
        check_line(&w.path, at, &wall_name(w, at), "a wall")?;
    }
    let mut mesh = base_mesh(scene, base)?;
    let tol = tolerance(&mesh);
    for (p, at) in &scene.partitions {
        mesh = mpm_mesh::split_along(&mesh, &points(p), tol)
            .map_err(|e| BuildError::at(at.clone(), format!("{at}: {e}")))?;
    }
    let grid = matches!(&scene.mesh, MeshSpec::Structured { elements, .. } if elements.is_grid());
    if wall_ends == WallEndsKind::Split && !grid {
        split_wall_ends(&mut mesh, scene, on_axis, tol);
    }
    Ok(mesh)
}

/// Both ends of every open wall, where the material goes on past them
/// ([`mpm_mesh::split_wall_end`]): not where another wall passes (two
/// walls meeting at a corner) or the axis of symmetry holds the end.
fn split_wall_ends(mesh: &mut TriMesh, scene: &Scene, on_axis: fn(Vec2, f64) -> bool, tol: f64) {
    let paths: Vec<Vec<Vec2>> = scene.walls.iter().map(|(w, _)| points(&w.path)).collect();
    for (k, path) in paths.iter().enumerate() {
        let n = path.len();
        if n < 2 || (path[0] - path[n - 1]).norm() <= tol {
            continue;
        }
        for (end, next) in [(path[0], path[1]), (path[n - 1], path[n - 2])] {
            let held = on_axis(end, tol)
                || paths
                    .iter()
                    .enumerate()
                    .any(|(j, other)| j != k && Polyline::new(other).project(end).0 <= tol);
            let along = next - end;
            if !held && along.norm() > 0.0 {
                mpm_mesh::split_wall_end(mesh, end, along / along.norm(), tol);
            }
        }
    }
}

/// A polyline `name` (`what`, written at `at`): two or more finite points.
fn check_line(line: &[Point], at: &KeyPath, name: &str, what: &str) -> Result<(), BuildError> {
    if line.len() < 2 {
        return Err(BuildError::at(
            at.clone(),
            format!("{name}: {what} needs at least two points"),
        ));
    }
    check_finite(line, at, name)
}

fn check_finite(line: &[Point], at: &KeyPath, name: &str) -> Result<(), BuildError> {
    match line
        .iter()
        .position(|p| !(p.0.is_finite() && p.1.is_finite()))
    {
        Some(i) => Err(BuildError::at(
            at.clone(),
            format!(
                "{name}: point {i} ({}, {}) is not a finite number",
                line[i].0, line[i].1
            ),
        )),
        None => Ok(()),
    }
}

/// The scene's mesh before it is split along the partitions.
fn base_mesh(scene: &Scene, base: &Path) -> Result<TriMesh, BuildError> {
    match &scene.mesh {
        MeshSpec::Gmsh(path) => mpm_mesh::read_msh_file(&base.join(path))
            .map(|g| g.mesh)
            .map_err(|e| BuildError::at(scene.mesh_at.clone(), format!("mesh: {e}"))),
        MeshSpec::Structured {
            x,
            y,
            cells,
            diagonal,
            elements,
        } => structured_mesh(scene, (*x, *y), *cells, *diagonal, *elements),
        MeshSpec::Polygon {
            outline,
            holes,
            constraints,
            size,
            min_angle,
            even_boundary,
        } => polygon_mesh(
            scene,
            (outline, holes, constraints),
            &MeshOptions {
                target_size: *size,
                min_angle_deg: *min_angle,
                even_boundary: *even_boundary,
            },
        ),
    }
}

/// A structured mesh of the box `x × y` in `cells` quads, each cut along
/// `diagonal` (a grid's quads always alike), its extent and count checked.
fn structured_mesh(
    scene: &Scene,
    (x, y): (Point, Point),
    cells: (usize, usize),
    diagonal: DiagonalKind,
    elements: ElementKind,
) -> Result<TriMesh, BuildError> {
    let at = &scene.mesh_at;
    if elements.is_grid() {
        check_grid(scene, diagonal)?;
    }
    for (key, (lo, hi)) in [("x", x), ("y", y)] {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(BuildError::at(
                at.join(key),
                format!(
                    "mesh.{key} = ({lo}, {hi}): give the box's extent as (min, max), min < max (m)"
                ),
            ));
        }
    }
    let per_quad = if diagonal == DiagonalKind::Crossed {
        4.0
    } else {
        2.0
    };
    let triangles = cells.0 as f64 * cells.1 as f64 * per_quad;
    if cells.0 == 0 || cells.1 == 0 || triangles > MAX_ESTIMATED_CELLS {
        return Err(BuildError::at(
            at.join("cells"),
            format!(
                "mesh.cells = ({}, {}): give at least one cell each way and at most \
                 {MAX_ESTIMATED_CELLS:.0e} triangles in all",
                cells.0, cells.1
            ),
        ));
    }
    // Walls and partitions must lie on mesh edges; a structured mesh
    // cannot be told, so wall_nodes / split_along check it.
    // A grid's triangles (its node numbering, boundary, walls and
    // fills' outlines) are its quads cut alike.
    let d = match diagonal {
        _ if elements.is_grid() => Diagonal::Right,
        DiagonalKind::Right => Diagonal::Right,
        DiagonalKind::Left => Diagonal::Left,
        DiagonalKind::Alternating => Diagonal::Alternating,
        DiagonalKind::Crossed => Diagonal::Crossed,
    };
    rectangle(x.0, y.0, x.1, y.1, cells.0, cells.1, d).map_err(|e| match e {
        MeshError::DegenerateCell { .. } => BuildError::at(
            at.clone(),
            format!(
                "mesh: the box ({}, {}) × ({}, {}) cannot be cut into {} × {} cells of \
                 measurable area: give its extent in metres, and fewer cells for a small box",
                x.0, x.1, y.0, y.1, cells.0, cells.1
            ),
        ),
        e => BuildError::at(at.clone(), format!("mesh: {e}")),
    })
}

/// A polygon's Delaunay mesh: its outline and holes checked, the walls'
/// and partitions' paths kept as edges beside its own constraints.
fn polygon_mesh(
    scene: &Scene,
    (outline, holes, constraints): (&[Point], &[Vec<Point>], &[Vec<Point>]),
    options: &MeshOptions,
) -> Result<TriMesh, BuildError> {
    let (outline_at, outline_name) = &scene.outline;
    check_finite(outline, outline_at, outline_name)?;
    let corners = match outline_at.keys().len() {
        1 => Corners::Unnumbered, // a silo's
        _ => Corners::Numbered,
    };
    check_simple(outline, outline_at, outline_name, corners)?;
    for (h, hole_at) in holes.iter().zip(&scene.holes_at) {
        check_finite(h, hole_at, &hole_at.to_string())?;
        check_simple(h, hole_at, &hole_at.to_string(), Corners::Numbered)?;
    }
    let domain = PolygonDomain {
        outline: points(outline),
        holes: holes.iter().map(|h| points(h)).collect(),
        constraints: constraints
            .iter()
            .chain(scene.walls.iter().map(|(w, _)| &w.path))
            .chain(scene.partitions.iter().map(|(p, _)| p))
            .map(|c| points(c))
            .collect(),
    };
    mesh_polygon(&domain, options).map_err(|e| in_scenario_words(e, scene))
}

/// What a grid of quads cannot have: a `Crossed` diagonal's centre nodes
/// and partitions, which would split its cells.
fn check_grid(scene: &Scene, diagonal: DiagonalKind) -> Result<(), BuildError> {
    let at = &scene.mesh_at;
    if diagonal == DiagonalKind::Crossed {
        return Err(BuildError::at(
            at.join("diagonal"),
            "mesh.diagonal: Crossed cuts each quad into four triangles round a centre node; \
             a grid of quads (`elements` Bilinear or Gimp) has no diagonal: remove it",
        ));
    }
    if let Some((_, p)) = scene.partitions.first() {
        return Err(BuildError::at(
            p.clone(),
            format!(
                "{p}: a partition splits the mesh along its line; a grid of quads (`elements` \
                 Bilinear or Gimp) cannot be split: use `elements: Triangles`"
            ),
        ));
    }
    Ok(())
}

/// A refusal of the polygon mesher about `scene`'s mesh, at the part it is
/// about and in the scenario's words.
fn in_scenario_words(e: MeshError, scene: &Scene) -> BuildError {
    let at = &scene.mesh_at;
    match e {
        MeshError::TooFewPoints { what, count, min } => {
            let (path, name) = scene.part(what);
            BuildError::at(
                path,
                format!("{name} has {count} point(s): it needs at least {min}"),
            )
        }
        MeshError::NonFinitePoint { what, index, x, y } => {
            let (path, name) = scene.part(what);
            BuildError::at(
                path,
                format!("{name}: point {index} ({x}, {y}) is not a finite number"),
            )
        }
        MeshError::ZeroAreaLoop { what } => {
            let (path, name) = scene.part(what);
            BuildError::at(
                path,
                format!("{name} encloses no area: its points lie on one line or repeat"),
            )
        }
        MeshError::HoleOutsideOutline {
            hole: k,
            index,
            x,
            y,
        }
        | MeshError::ConstraintOutsideOutline {
            constraint: k,
            index,
            x,
            y,
        } => {
            let part = match e {
                MeshError::HoleOutsideOutline { .. } => DomainPart::Hole(k),
                _ => DomainPart::Constraint(k),
            };
            let (path, name) = scene.part(part);
            BuildError::at(
                path,
                format!(
                    "{name}: point {index} ({}, {}) lies outside {}; it must lie inside",
                    short(x),
                    short(y),
                    scene.outline.1
                ),
            )
        }
        MeshError::InvalidParameter {
            name: "target_size",
            value,
            expected,
        } => BuildError::at(at.join("size"), format!("{at}.size = {value} {expected}")),
        MeshError::InvalidParameter {
            name: "min_angle_deg",
            value,
            ..
        } => BuildError::at(
            at.join("min_angle"),
            format!(
                "{at}.min_angle = {value}: give the smallest angle of the triangles in [0, 60)°; \
                 20–30 is usual (above 30 counts as 30)"
            ),
        ),
        MeshError::Triangulation { x, y, .. } => BuildError::at(
            at.clone(),
            format!(
                "mesh: the point ({x}, {y}) cannot be meshed: each coordinate must be 0, or between \
                 1.8e-43 and 3.2e60 m in size"
            ),
        ),
        MeshError::RefinementIncomplete { vertices } => BuildError::at(
            at.clone(),
            format!(
                "mesh: refinement stopped after {vertices} vertices without meeting the size and \
                 angle limits: increase {at}.size or lower {at}.min_angle (above ~30° it may not finish)"
            ),
        ),
        other => BuildError::at(at.clone(), format!("mesh: {other}")),
    }
}
