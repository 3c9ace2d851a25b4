//! URDF import: parses a URDF document with `urdf-rs` and converts it into an
//! [`exoforge_core::Model`] with exact URDF semantics.
//!
//! # Semantics
//!
//! * A joint's `<origin xyz rpy>` is the pose of the child link frame in the parent link frame at
//!   q = 0, with R = Rz(yaw)·Ry(pitch)·Rx(roll) (fixed axes X, Y, Z). `<axis xyz>` is given in
//!   the joint (= child link) frame, defaults to (1, 0, 0) and is normalised; a zero axis on a
//!   movable joint is an error.
//! * `<inertial>`: `<origin xyz>` is the centre of mass in the link frame, and the tensor
//!   `ixx … izz` is about the CoM in the axes of the inertial frame rotated by `<origin rpy>`, so
//!   the link-frame tensor is R I Rᵀ.
//! * `revolute` and `prismatic` joints keep their `<limit>` (lower, upper, effort, velocity;
//!   infinite values mean "no limit" and become `None`); `<limit>` is required for them, as the
//!   URDF specification says. `continuous` is revolute without position limits (effort and
//!   velocity are kept when a `<limit>` is given). `fixed` joints weld the child link (and its
//!   whole fixed subtree) to the nearest movable ancestor, or to the world; welded links stay
//!   queryable as [`exoforge_core::model::Frame`]s.
//! * The root link (the only link that is never a child) is welded to the world and kept as a
//!   frame attached to the world.
//! * `floating`, `planar` (and urdf-rs's non-standard `spherical`) joints and `<mimic>` are
//!   rejected. `<dynamics>`, `<calibration>`, `<safety_controller>`, visuals, collisions and
//!   non-URDF elements (`<gazebo>`, `<transmission>`) are ignored; non-zero damping or friction
//!   gives a warning, and so does a revolute/prismatic joint whose lower and upper limits are
//!   equal (URDF 1.0 defaults a missing `lower`/`upper` to 0). With `<robot version="1.2">`,
//!   urdf-rs reads missing limits as infinite, i.e. unlimited.
//! * The gravity vector is given in the world frame, which is the root link's frame.
//!
//! # Joint (= body = degree-of-freedom) order
//!
//! The model's movable joints appear **in the order of the URDF document** whenever that order is
//! topological (every joint after the movable joint that carries its parent link). Otherwise the
//! order is the topological order that is closest to the document order: Kahn's algorithm that
//! always takes, among the joints whose parent body is already placed, the one that comes first
//! in the file. [`UrdfModel::joint_names`] returns that order, which is the order of τ, q, q̇, q̈.
//!
//! # Missing `<inertial>`
//!
//! urdf-rs 0.10 replaces a missing `<inertial>` by a default (mass 0) and a missing `<limit>` by
//! zeros, so it cannot tell "absent" from "explicitly zero". This module therefore runs a light,
//! lenient pre-scan of the raw XML text (a small tag tokenizer that understands comments, CDATA,
//! processing instructions, DOCTYPE and quoted attributes — no extra crate) and records which
//! top-level `<link>`s have an `<inertial>` child and which `<joint>`s have a `<limit>` child.
//! A link without `<inertial>` is massless; a warning names it when a joint moves it: always when
//! it is the link of a movable body, and, for a link welded to a movable body, when the whole
//! rigid body it belongs to is massless (massless marker frames on massive links are common and
//! harmless). Links welded to the world never warn.

use crate::number::compact;
use exoforge_core::model::{
    validate_inertia, BodyId, Joint, JointKind, JointLimits, Model, ModelBuilder, ModelError,
};
use exoforge_core::spatial::{rpy, Mat3, SpatialInertia, Transform, Vec3};
use std::collections::{BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A URDF robot converted into an Exoforge model.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfModel {
    /// The model: one body per movable joint (named after its child link), every welded link
    /// (including the root) as a frame.
    pub model: Model,
    /// Non-fatal findings (massless moving links, ignored joint friction, empty joint ranges).
    pub warnings: Vec<String>,
}

impl UrdfModel {
    /// Names of the movable joints in model order (see the module documentation).
    pub fn joint_names(&self) -> Vec<&str> {
        self.model.joint_names().collect()
    }

    /// Names of the moving bodies (the child links of the movable joints) in model order.
    pub fn body_names(&self) -> Vec<&str> {
        self.model
            .bodies()
            .iter()
            .map(|b| b.name.as_str())
            .collect()
    }
}

/// Everything that can go wrong while reading a URDF. Every variant names the offending link or
/// joint and the value.
#[derive(Debug, Error)]
pub enum UrdfError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// Any error found in a file, wrapped with the file's path.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The URDF file.
        path: PathBuf,
        /// The error found in it.
        source: Box<UrdfError>,
    },
    /// The XML is malformed or does not follow the URDF schema (message from urdf-rs).
    #[error("malformed URDF: {message}")]
    Parse {
        /// urdf-rs's message.
        message: String,
    },
    /// Elements nested deeper than [`MAX_XML_DEPTH`] (checked before urdf-rs, whose recursive
    /// reader overflows the stack on some ten thousand levels).
    #[error("line {line}: elements nested {MAX_XML_DEPTH} deep; allowed at most {MAX_XML_DEPTH} levels (a URDF needs fewer than 10)")]
    TooDeep {
        /// Line (1-based) of the element that reaches the limit.
        line: u64,
    },
    /// More `<link>` or `<joint>` elements than [`MAX_URDF_LINKS`] (checked before urdf-rs: a
    /// 50 000-link document took 13 s and 0.8 GB to parse, and its dynamics minutes).
    #[error("{count} <{element}> elements; allowed at most {MAX_URDF_LINKS} (a humanoid robot or an exoskeleton has fewer than 100)")]
    TooManyElements {
        /// `link` or `joint`.
        element: &'static str,
        /// The number found.
        count: usize,
    },
    /// The robot has no `<link>` at all.
    #[error("the robot has no <link>")]
    NoLinks,
    /// Two links with one name.
    #[error("duplicate link name '{link}'")]
    DuplicateLink {
        /// The repeated name.
        link: String,
    },
    /// Two joints with one name.
    #[error("duplicate joint name '{joint}'")]
    DuplicateJoint {
        /// The repeated name.
        joint: String,
    },
    /// A joint's parent or child names a link that does not exist.
    #[error("joint '{joint}': unknown {role} link '{link}'")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The link name it gives.
        link: String,
    },
    /// A link that is the child of two joints (not a tree).
    #[error(
        "link '{link}' is the child of two joints, '{first}' and '{second}': a URDF must be a tree"
    )]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint that has it as child.
        first: String,
        /// The second joint that has it as child.
        second: String,
    },
    /// More than one link that is never a child (a forest, not one tree).
    #[error(
        "more than one root link (a link that is never a child): {}; a URDF must be one tree",
        quoted(roots)
    )]
    MultipleRoots {
        /// The root links.
        roots: Vec<String>,
    },
    /// Joints that form a closed loop.
    #[error(
        "the joints {} form a cycle through the links {}",
        quoted(joints),
        quoted(links)
    )]
    Cycle {
        /// The links on the loop.
        links: Vec<String>,
        /// The joints on the loop.
        joints: Vec<String>,
    },
    /// A joint type other than revolute, continuous, prismatic or fixed.
    #[error("joint '{joint}': type '{kind}' is not supported (only revolute, continuous, prismatic and fixed)")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type, e.g. "floating", "planar".
        kind: String,
    },
    /// A `<mimic>` element (coupled joints are not modelled).
    #[error("joint '{joint}': <mimic joint=\"{leader}\"> is not supported")]
    Mimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it would follow.
        leader: String,
    },
    /// A joint axis that is zero or not finite.
    #[error("joint '{joint}': axis ({}, {}, {}) is zero or not finite; allowed: a finite non-zero vector", compact(axis[0]), compact(axis[1]), compact(axis[2]))]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis as written (joint frame).
        axis: [f64; 3],
    },
    /// A revolute or prismatic joint without the `<limit>` the URDF specification requires.
    #[error("joint '{joint}' of type {kind} has no <limit>, which the URDF specification requires (use 'continuous' for an unlimited revolute joint)")]
    MissingLimit {
        /// The joint.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A `<limit>` with a NaN, a negative effort or velocity, or lower above upper.
    #[error("joint '{joint}': {reason}")]
    BadLimit {
        /// The joint.
        joint: String,
        /// Which limit, its value and what is allowed.
        reason: String,
    },
    /// A link with a negative mass.
    #[error("link '{link}': negative mass {} kg; allowed: ≥ 0", compact(*mass_kg))]
    NegativeMass {
        /// The link.
        link: String,
        /// Its `<mass value>` (kg).
        mass_kg: f64,
    },
    /// An inertia tensor that is not finite, not positive semi-definite or breaks the
    /// triangle inequality.
    #[error("link '{link}': non-physical inertia (ixx={ixx}, ixy={ixy}, ixz={ixz}, iyy={iyy}, iyz={iyz}, izz={izz} kg·m²): {reason}", ixx = compact(tensor[0]), ixy = compact(tensor[1]), ixz = compact(tensor[2]), iyy = compact(tensor[3]), iyz = compact(tensor[4]), izz = compact(tensor[5]))]
    BadInertia {
        /// The link.
        link: String,
        /// (ixx, ixy, ixz, iyy, iyz, izz) as written (kg·m², about the CoM in the inertial frame).
        tensor: [f64; 6],
        /// Which condition fails.
        reason: String,
    },
    /// A non-finite number in an `<origin>` (`what` says which element).
    #[error("{what}: <origin> has a non-finite value (xyz = {xyz:?}, rpy = {rpy:?})")]
    NonFiniteOrigin {
        /// The element, e.g. `joint 'knee'` or `link 'thigh' <inertial>`.
        what: String,
        /// Its translation (m).
        xyz: [f64; 3],
        /// Its roll, pitch, yaw (rad).
        rpy: [f64; 3],
    },
    /// The model builder refused the parsed tree ([`ModelError`]).
    #[error("building the model: {0}")]
    Model(#[from] ModelError),
}

impl UrdfError {
    /// The error without its [`UrdfError::InFile`] wrapper.
    pub fn inner(&self) -> &UrdfError {
        match self {
            UrdfError::InFile { source, .. } => source.inner(),
            other => other,
        }
    }
}

fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Reads and converts a URDF file. Errors are wrapped in [`UrdfError::InFile`] (or are
/// [`UrdfError::Io`]) so that the message names the file.
pub fn load_urdf_file(path: &Path, gravity_mps2: Vec3) -> Result<UrdfModel, UrdfError> {
    let xml = crate::input::read_text(path)?;
    parse_urdf_str(&xml, gravity_mps2).map_err(|e| UrdfError::InFile {
        path: path.to_path_buf(),
        source: Box::new(e),
    })
}

/// Parses and converts a URDF document given as a string; `gravity_mps2` is the gravitational
/// acceleration in the world (= root link) frame, e.g. (0, 0, −9.81).
pub fn parse_urdf_str(xml: &str, gravity_mps2: Vec3) -> Result<UrdfModel, UrdfError> {
    let scan = prescan(xml);
    if let Some(line) = scan.too_deep_at_line {
        return Err(UrdfError::TooDeep { line });
    }
    for (element, count) in [("link", scan.links), ("joint", scan.joints)] {
        if count > MAX_URDF_LINKS {
            return Err(UrdfError::TooManyElements { element, count });
        }
    }
    let robot = urdf_rs::read_from_string(xml).map_err(|e| UrdfError::Parse {
        message: e.to_string(),
    })?;
    convert(&robot, &scan, gravity_mps2)
}

/// Which links have `<inertial>` and which joints have `<limit>`, from the raw text.
#[derive(Debug, Default)]
struct Prescan {
    links_with_inertial: HashSet<String>,
    joints_with_limit: HashSet<String>,
    /// Line of the first element opened at depth [`MAX_XML_DEPTH`] (the scan stops there).
    too_deep_at_line: Option<u64>,
    /// `<link>` and `<joint>` elements directly under `<robot>`.
    links: usize,
    joints: usize,
}

/// Deepest element nesting accepted in a URDF document.
pub const MAX_XML_DEPTH: usize = 256;

/// Most links (and most joints) accepted in a URDF document.
pub const MAX_URDF_LINKS: usize = 1000;

/// What a movable joint becomes.
struct MovableJoint {
    joint: Joint,
    /// Doc index of the movable joint carrying the parent link (None = world).
    parent_anchor: Option<usize>,
    /// X_tree: from the parent body frame to this joint's frame at q = 0.
    placement: Transform,
}

/// Where a link sits: the movable joint (doc index) whose body carries it, and ˡX_body.
#[derive(Clone, Copy)]
struct LinkPlacement {
    anchor: Option<usize>,
    x_from_anchor: Transform,
}

fn convert(
    robot: &urdf_rs::Robot,
    scan: &Prescan,
    gravity_mps2: Vec3,
) -> Result<UrdfModel, UrdfError> {
    let mut warnings = Vec::new();
    if robot.links.is_empty() {
        return Err(UrdfError::NoLinks);
    }
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, link) in robot.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateLink {
                link: link.name.clone(),
            });
        }
    }
    let mut joint_names = HashSet::new();
    for joint in &robot.joints {
        if !joint_names.insert(joint.name.as_str()) {
            return Err(UrdfError::DuplicateJoint {
                joint: joint.name.clone(),
            });
        }
    }

    // Topology: parent and child link of every joint, the joint above every link.
    let n_links = robot.links.len();
    let mut parent_joint: Vec<Option<usize>> = vec![None; n_links];
    let mut ends = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        let find = |role: &'static str, name: &str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: joint.name.clone(),
                    role,
                    link: name.to_string(),
                })
        };
        let parent = find("parent", &joint.parent.link)?;
        let child = find("child", &joint.child.link)?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::TwoParents {
                link: joint.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: joint.name.clone(),
            });
        }
        parent_joint[child] = Some(j);
        ends.push((parent, child));
    }
    let roots: Vec<usize> = (0..n_links)
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    if roots.len() > 1 {
        return Err(UrdfError::MultipleRoots {
            roots: roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
        });
    }
    let Some(&root) = roots.first() else {
        return Err(find_cycle(robot, &parent_joint, &ends, 0));
    };

    // Every link must hang below the root; one that does not sits on a cycle.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n_links];
    for (j, &(parent, _)) in ends.iter().enumerate() {
        children[parent].push(j);
    }
    let mut reached = vec![false; n_links];
    let mut stack = vec![root];
    while let Some(link) = stack.pop() {
        reached[link] = true;
        stack.extend(children[link].iter().map(|&j| ends[j].1));
    }
    if let Some(unreached) = (0..n_links).find(|&l| !reached[l]) {
        return Err(find_cycle(robot, &parent_joint, &ends, unreached));
    }

    // Joint-level checks, in document order.
    let mut movable: HashMap<usize, Joint> = HashMap::new();
    for (j, joint) in robot.joints.iter().enumerate() {
        if let Some(m) = convert_joint(joint, scan, &mut warnings)? {
            movable.insert(j, m);
        }
        check_origin(&joint.origin, || format!("joint '{}'", joint.name))?;
    }
    // Link inertias (link frame).
    let mut inertia = Vec::with_capacity(n_links);
    for link in &robot.links {
        inertia.push(link_inertia(link)?);
    }

    // Place every link relative to the body that carries it, walking down from the root
    // (iteratively: a URDF chain may be long).
    let mut placement: Vec<Option<LinkPlacement>> = vec![None; n_links];
    placement[root] = Some(LinkPlacement {
        anchor: None,
        x_from_anchor: Transform::identity(),
    });
    let mut movable_info: HashMap<usize, MovableJoint> = HashMap::new();
    stack.push(root);
    while let Some(link) = stack.pop() {
        let here = placement[link].expect("placed before being pushed");
        for &j in children[link].iter().rev() {
            let joint = &robot.joints[j];
            let child = ends[j].1;
            let x_joint = Transform::from_pose(
                rpy(
                    joint.origin.rpy[0],
                    joint.origin.rpy[1],
                    joint.origin.rpy[2],
                ),
                Vec3::from(joint.origin.xyz.0),
            );
            let x_child = x_joint.compose(&here.x_from_anchor);
            placement[child] = Some(match movable.remove(&j) {
                Some(m) => {
                    movable_info.insert(
                        j,
                        MovableJoint {
                            joint: m,
                            parent_anchor: here.anchor,
                            placement: x_child,
                        },
                    );
                    LinkPlacement {
                        anchor: Some(j),
                        x_from_anchor: Transform::identity(),
                    }
                }
                None => LinkPlacement {
                    anchor: here.anchor,
                    x_from_anchor: x_child,
                },
            });
            stack.push(child);
        }
    }
    let placement: Vec<LinkPlacement> = placement
        .into_iter()
        .map(|p| p.expect("every link is reachable from the root"))
        .collect();

    // Joint order: document order if topological, else the closest topological order.
    let mut waiting: HashMap<Option<usize>, Vec<usize>> = HashMap::new();
    for (&j, m) in &movable_info {
        waiting.entry(m.parent_anchor).or_default().push(j);
    }
    let mut ready: BTreeSet<usize> = waiting
        .remove(&None)
        .unwrap_or_default()
        .into_iter()
        .collect();
    let mut order = Vec::with_capacity(movable_info.len());
    while let Some(j) = ready.pop_first() {
        order.push(j);
        ready.extend(waiting.remove(&Some(j)).unwrap_or_default());
    }
    debug_assert_eq!(order.len(), movable_info.len());

    // Build: bodies in joint order, then the welded links (the root first, then the fixed
    // joints' children in document order). The model is never modified after `build`, which
    // derives cached constants (the planar fast path) from it.
    let mut builder = ModelBuilder::new(robot.name.clone(), gravity_mps2);
    let mut body_of: HashMap<usize, BodyId> = HashMap::new();
    for &j in &order {
        let m = movable_info.remove(&j).expect("each movable joint once");
        let parent = m.parent_anchor.map(|a| body_of[&a]);
        let child = ends[j].1;
        let id = builder.add_body(
            robot.links[child].name.clone(),
            parent,
            m.joint,
            m.placement,
            inertia[child],
        )?;
        body_of.insert(j, id);
    }
    let welded = std::iter::once(root).chain(
        (0..robot.joints.len())
            .filter(|j| !body_of.contains_key(j))
            .map(|j| ends[j].1),
    );
    for l in welded {
        let p = &placement[l];
        builder.add_fixed(
            robot.links[l].name.clone(),
            p.anchor.map(|a| body_of[&a]),
            p.x_from_anchor,
            inertia[l],
        )?;
    }
    let model = builder.build();
    let mut moving_links: Vec<Vec<usize>> = vec![Vec::new(); model.dof()];
    for (l, p) in placement.iter().enumerate() {
        if let Some(a) = p.anchor {
            moving_links[body_of[&a]].push(l);
        }
    }

    // Massless moving links.
    for (b, links) in moving_links.iter().enumerate() {
        let body = &model.bodies()[b];
        let composite_massless = body.inertia.mass_kg == 0.0;
        for &l in links {
            let name = &robot.links[l].name;
            if scan.links_with_inertial.contains(name) {
                continue;
            }
            if *name == body.name {
                let mut w = format!(
                    "link '{name}' has no <inertial> and is moved by joint '{}': treated as \
                     massless",
                    body.joint.name
                );
                if composite_massless {
                    w.push_str(
                        " (with its welded links the body has zero mass, so the mass matrix \
                         may be singular)",
                    );
                }
                warnings.push(w);
            } else if composite_massless {
                warnings.push(format!(
                    "link '{name}' has no <inertial> and is welded to link '{}', moved by joint \
                     '{}': the whole body is massless, so the mass matrix may be singular",
                    body.name, body.joint.name
                ));
            }
        }
    }
    Ok(UrdfModel { model, warnings })
}

/// The movable joint of a URDF joint, `None` for a fixed joint; checks type, mimic, axis, limits.
fn convert_joint(
    joint: &urdf_rs::Joint,
    scan: &Prescan,
    warnings: &mut Vec<String>,
) -> Result<Option<Joint>, UrdfError> {
    use urdf_rs::JointType as T;
    let name = &joint.name;
    let kind_name = match joint.joint_type {
        T::Revolute => "revolute",
        T::Continuous => "continuous",
        T::Prismatic => "prismatic",
        T::Fixed => "fixed",
        T::Floating => "floating",
        T::Planar => "planar",
        T::Spherical => "spherical",
    };
    let kind = match joint.joint_type {
        T::Revolute | T::Continuous => JointKind::Revolute,
        T::Prismatic => JointKind::Prismatic,
        T::Fixed => return Ok(None),
        T::Floating | T::Planar | T::Spherical => {
            return Err(UrdfError::UnsupportedJoint {
                joint: name.clone(),
                kind: kind_name.into(),
            })
        }
    };
    if let Some(mimic) = &joint.mimic {
        return Err(UrdfError::Mimic {
            joint: name.clone(),
            leader: mimic.joint.clone(),
        });
    }
    let axis = normalised(&joint.axis.xyz.0).ok_or_else(|| UrdfError::BadAxis {
        joint: name.clone(),
        axis: joint.axis.xyz.0,
    })?;
    let lim = &joint.limit;
    let has_limit = scan.joints_with_limit.contains(name) || *lim != urdf_rs::JointLimit::default();
    let bad = |reason: String| UrdfError::BadLimit {
        joint: name.clone(),
        reason,
    };
    let finite_or_none = |what: &str, v: f64| -> Result<Option<f64>, UrdfError> {
        if v.is_nan() {
            Err(bad(format!("{what} limit is NaN")))
        } else {
            Ok(v.is_finite().then_some(v))
        }
    };
    let rate = |what: &str, v: f64| -> Result<Option<f64>, UrdfError> {
        let v = finite_or_none(what, v)?;
        match v {
            Some(x) if x < 0.0 => Err(bad(format!("{what} limit {x} is negative; allowed: ≥ 0"))),
            _ => Ok(v),
        }
    };
    let limits = if joint.joint_type == T::Continuous {
        if has_limit {
            JointLimits {
                lower: None,
                upper: None,
                effort: rate("effort", lim.effort)?,
                velocity: rate("velocity", lim.velocity)?,
            }
        } else {
            JointLimits::default()
        }
    } else {
        if !has_limit {
            return Err(UrdfError::MissingLimit {
                joint: name.clone(),
                kind: kind_name.into(),
            });
        }
        let lower = finite_or_none("lower", lim.lower)?;
        let upper = finite_or_none("upper", lim.upper)?;
        if lim.lower > lim.upper {
            return Err(bad(format!(
                "lower limit {} is above upper limit {}",
                lim.lower, lim.upper
            )));
        }
        if lim.lower == lim.upper {
            warnings.push(format!(
                "joint '{name}': lower = upper = {} (URDF 1.0 defaults a missing lower/upper to \
                 0): the joint has no range of motion",
                lim.lower
            ));
        }
        JointLimits {
            lower,
            upper,
            effort: rate("effort", lim.effort)?,
            velocity: rate("velocity", lim.velocity)?,
        }
    };
    if let Some(d) = &joint.dynamics {
        if d.damping != 0.0 || d.friction != 0.0 {
            warnings.push(format!(
                "joint '{name}': <dynamics damping=\"{}\" friction=\"{}\"> is ignored (rigid-body \
                 torques only)",
                d.damping, d.friction
            ));
        }
    }
    let joint = match kind {
        JointKind::Revolute => Joint::revolute(name.clone(), axis),
        JointKind::Prismatic => Joint::prismatic(name.clone(), axis),
    };
    Ok(Some(joint.with_limits(limits)))
}

/// The unit vector along `v`, or `None` if `v` is zero or not finite. Scales first, so that
/// very small or very large (finite) vectors are normalised without under- or overflow.
fn normalised(v: &[f64; 3]) -> Option<Vec3> {
    let v = Vec3::from(*v);
    let scale = v.amax();
    if !scale.is_finite() || scale == 0.0 {
        return None;
    }
    let u = v / scale;
    Some(u / u.norm())
}

fn check_origin(pose: &urdf_rs::Pose, what: impl Fn() -> String) -> Result<(), UrdfError> {
    if pose
        .xyz
        .iter()
        .chain(pose.rpy.iter())
        .all(|v| v.is_finite())
    {
        Ok(())
    } else {
        Err(UrdfError::NonFiniteOrigin {
            what: what(),
            xyz: pose.xyz.0,
            rpy: pose.rpy.0,
        })
    }
}

/// The link's spatial inertia in the link frame: CoM = inertial xyz, I_link = R I Rᵀ.
fn link_inertia(link: &urdf_rs::Link) -> Result<SpatialInertia, UrdfError> {
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    let i = &inertial.inertia;
    let tensor = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if mass < 0.0 {
        return Err(UrdfError::NegativeMass {
            link: link.name.clone(),
            mass_kg: mass,
        });
    }
    let inertia = Mat3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    validate_inertia(&inertia, mass).map_err(|reason| UrdfError::BadInertia {
        link: link.name.clone(),
        tensor,
        reason,
    })?;
    check_origin(&inertial.origin, || {
        format!("link '{}' <inertial>", link.name)
    })?;
    let o = &inertial.origin;
    let r = rpy(o.rpy[0], o.rpy[1], o.rpy[2]);
    let inertia_link = r * inertia * r.transpose();
    let inertia_link = (inertia_link + inertia_link.transpose()) * 0.5;
    Ok(SpatialInertia::from_com(
        mass,
        Vec3::from(o.xyz.0),
        inertia_link,
    ))
}

/// The cycle reached by following parent joints up from `start` (which cannot reach the root).
fn find_cycle(
    robot: &urdf_rs::Robot,
    parent_joint: &[Option<usize>],
    ends: &[(usize, usize)],
    start: usize,
) -> UrdfError {
    let mut seen = vec![false; parent_joint.len()];
    let mut link = start;
    // Every link here has a parent joint (else it would be a root): walk up until a repeat.
    while !seen[link] {
        seen[link] = true;
        match parent_joint[link] {
            Some(j) => link = ends[j].0,
            None => break,
        }
    }
    let first = link;
    let (mut links, mut joints) = (Vec::new(), Vec::new());
    loop {
        links.push(robot.links[link].name.clone());
        let Some(j) = parent_joint[link] else { break };
        joints.push(robot.joints[j].name.clone());
        link = ends[j].0;
        if link == first {
            break;
        }
    }
    links.reverse();
    joints.reverse();
    UrdfError::Cycle { links, joints }
}

// ---------------------------------------------------------------------------------------------
// Pre-scan of the raw XML.

fn prescan(xml: &str) -> Prescan {
    let mut scan = Prescan::default();
    let b = xml.as_bytes();
    let n = b.len();
    // Open elements: (local name, value of the `name` attribute).
    let mut stack: Vec<(String, Option<String>)> = Vec::new();
    let mut i = 0;
    while i < n {
        let Some(lt) = find(b, i, b"<") else { break };
        i = lt;
        if b[i..].starts_with(b"<!--") {
            i = find(b, i + 4, b"-->").map_or(n, |e| e + 3);
        } else if b[i..].starts_with(b"<![CDATA[") {
            i = find(b, i + 9, b"]]>").map_or(n, |e| e + 3);
        } else if b[i..].starts_with(b"<?") {
            i = find(b, i + 2, b"?>").map_or(n, |e| e + 2);
        } else if b[i..].starts_with(b"<!") {
            i = skip_declaration(b, i + 2);
        } else if b[i..].starts_with(b"</") {
            stack.pop();
            i = find(b, i + 2, b">").map_or(n, |e| e + 1);
        } else {
            let (tag, next) = read_start_tag(xml, i + 1);
            i = next;
            let Some(tag) = tag else { continue };
            let depth = stack.len();
            if depth == 1 {
                match tag.name.as_str() {
                    "link" => scan.links += 1,
                    "joint" => scan.joints += 1,
                    _ => {}
                }
            }
            if depth == 2 {
                let (parent, parent_name) = &stack[1];
                match (parent.as_str(), tag.name.as_str(), parent_name) {
                    ("link", "inertial", Some(p)) => {
                        scan.links_with_inertial.insert(p.clone());
                    }
                    ("joint", "limit", Some(p)) => {
                        scan.joints_with_limit.insert(p.clone());
                    }
                    _ => {}
                }
            }
            if !tag.self_closing {
                if stack.len() + 1 >= MAX_XML_DEPTH {
                    let line = 1 + b[..lt].iter().filter(|&&c| c == b'\n').count() as u64;
                    scan.too_deep_at_line = Some(line);
                    break;
                }
                stack.push((tag.name, tag.name_attr));
            }
        }
    }
    scan
}

struct StartTag {
    /// Local name (namespace prefix removed).
    name: String,
    name_attr: Option<String>,
    self_closing: bool,
}

fn find(b: &[u8], from: usize, pat: &[u8]) -> Option<usize> {
    if from >= b.len() {
        return None;
    }
    b[from..]
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|p| p + from)
}

/// Skips `<!DOCTYPE … [ … ]>` (from just after `<!`), honouring quotes and the internal subset.
fn skip_declaration(b: &[u8], mut i: usize) -> usize {
    let mut depth = 0usize;
    let mut quote = None;
    while i < b.len() {
        let c = b[i];
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None => match c {
                b'"' | b'\'' => quote = Some(c),
                b'[' => depth += 1,
                b']' => depth = depth.saturating_sub(1),
                b'>' if depth == 0 => return i + 1,
                _ => {}
            },
        }
        i += 1;
    }
    b.len()
}

/// Reads a start tag from just after its `<`; returns the tag (None if it has no name) and the
/// index after its `>`. All delimiters are ASCII, so every slice boundary is a char boundary.
fn read_start_tag(xml: &str, start: usize) -> (Option<StartTag>, usize) {
    let b = xml.as_bytes();
    let n = b.len();
    let is_space = |c: u8| c.is_ascii_whitespace();
    let is_delim = |c: u8| is_space(c) || c == b'/' || c == b'>' || c == b'=';
    let mut i = start;
    while i < n && !is_delim(b[i]) {
        i += 1;
    }
    let qname = &xml[start..i];
    let name = qname.rsplit(':').next().unwrap_or(qname).to_string();
    let mut name_attr = None;
    loop {
        while i < n && is_space(b[i]) {
            i += 1;
        }
        if i >= n {
            return (None, n);
        }
        match b[i] {
            b'>' => {
                let tag = StartTag {
                    name,
                    name_attr,
                    self_closing: false,
                };
                return (Some(tag).filter(|t| !t.name.is_empty()), i + 1);
            }
            b'/' if b.get(i + 1) == Some(&b'>') => {
                let tag = StartTag {
                    name,
                    name_attr,
                    self_closing: true,
                };
                return (Some(tag).filter(|t| !t.name.is_empty()), i + 2);
            }
            _ => {}
        }
        // An attribute: name, optional spaces, '=', optional spaces, quoted value.
        let a0 = i;
        while i < n && !is_delim(b[i]) {
            i += 1;
        }
        let attr = &xml[a0..i];
        while i < n && is_space(b[i]) {
            i += 1;
        }
        if i < n && b[i] == b'=' {
            i += 1;
            while i < n && is_space(b[i]) {
                i += 1;
            }
            if i < n && (b[i] == b'"' || b[i] == b'\'') {
                let q = b[i];
                let v0 = i + 1;
                let v1 = b[v0..].iter().position(|&c| c == q).map_or(n, |p| p + v0);
                if attr == "name" {
                    name_attr = Some(decode_entities(&xml[v0..v1]));
                }
                i = (v1 + 1).min(n);
            }
        } else if a0 == i {
            // A stray delimiter ('/' or '='): step over it so that the scan always advances.
            i += 1;
        }
    }
}

/// Replaces the five predefined XML entities and numeric character references.
fn decode_entities(s: &str) -> String {
    if !s.contains('&') {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(p) = rest.find('&') {
        out.push_str(&rest[..p]);
        rest = &rest[p..];
        let Some(end) = rest.find(';') else { break };
        let entity = &rest[1..end];
        let decoded = match entity {
            "lt" => Some('<'),
            "gt" => Some('>'),
            "amp" => Some('&'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            _ => entity
                .strip_prefix("#x")
                .or_else(|| entity.strip_prefix("#X"))
                .map(|h| u32::from_str_radix(h, 16))
                .or_else(|| entity.strip_prefix('#').map(|d| d.parse::<u32>()))
                .and_then(|r| r.ok())
                .and_then(char::from_u32),
        };
        match decoded {
            Some(c) => {
                out.push(c);
                rest = &rest[end + 1..];
            }
            None => {
                out.push('&');
                rest = &rest[1..];
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prescan_finds_inertial_and_limit_children_only_at_the_right_depth() {
        let xml = r#"<?xml version="1.0"?>
<!DOCTYPE robot [ <!ENTITY x "y"> ]>
<robot name="r">
  <!-- <link name="commented"><inertial/></link> -->
  <link name="a&amp;b"><inertial><mass value="1"/></inertial></link>
  <link name = 'c' ><visual><inertial/></visual></link>
  <link name="d"/>
  <gazebo><link name="e"><inertial/></link></gazebo>
  <joint name="j" type="revolute"><limit effort="1" velocity="1"/></joint>
  <joint name="k" type="continuous"></joint>
</robot>"#;
        let s = prescan(xml);
        assert_eq!(s.links_with_inertial, HashSet::from(["a&b".to_string()]));
        assert_eq!(s.joints_with_limit, HashSet::from(["j".to_string()]));
        // The robot's own links (not the commented one or the plugin's).
        assert_eq!((s.links, s.joints), (3, 2));
    }

    #[test]
    fn a_document_of_too_many_links_is_refused_before_parsing() {
        let links: String = (0..=MAX_URDF_LINKS)
            .map(|i| format!("<link name=\"l{i}\"/>"))
            .collect();
        let e = parse_urdf_str(&format!("<robot name=\"r\">{links}</robot>"), Vec3::zeros())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("1001 <link> elements") && e.contains("at most 1000"),
            "{e}"
        );
    }

    #[test]
    fn prescan_terminates_on_garbage() {
        for xml in [
            "<", "<a", "<a b", "<a b=", "<a b='", "</", "<!", "<!--", "<a/ = >", "&#;<",
        ] {
            let _ = prescan(xml);
        }
        assert_eq!(decode_entities("&#65;&#x42;&bogus;&"), "AB&bogus;&");
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        // Issue 17 item 4: 20,000 nested unknown elements overflowed the stack in urdf-rs.
        let n = 20_000;
        let xml = format!(
            "<robot name=\"r\">\n<link name=\"a\"/>\n{}{}</robot>",
            "<x>".repeat(n),
            "</x>".repeat(n)
        );
        let e = parse_urdf_str(&xml, Vec3::zeros()).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("256"), "{e}");
        // A modest depth of unknown elements is still fine.
        let xml = format!(
            "<robot name=\"r\"><link name=\"a\"/>{}{}</robot>",
            "<x>".repeat(200),
            "</x>".repeat(200)
        );
        parse_urdf_str(&xml, Vec3::zeros()).unwrap();
    }
}
