//! A DATBOX folder back to a [`Deck`], each field read at the columns where LMGC90's own
//! readers take it (see [`super::format`]): a value one column off is an error naming the file
//! and line, as it is for LMGC90. Read: RBDY3 bodies with a PLAIN bulk element, an NO6xx node
//! and one POLYR or PLANx contactor (BODIES.DAT); RIGID bulk laws and gravity
//! (BULK_BEHAV.DAT); contact laws and see tables (TACT_BEHAV.DAT); initial displacements,
//! velocities and frames (DOF.INI, optional: bodies then start at rest in their BODIES.DAT
//! frame); driven dofs (DRV_DOF.DAT, optional).

use super::format::{columns, keyed_int, keyed_real, parse_real, read_triple};
use super::{ContactLaw, Contactor, Deck, DeckBody, DrivenDof, DrivenKind, Material, SeeTable};
use crate::error::{GkError, Result};
use crate::limits;
use std::path::Path;

/// Read the deck in `dir` (a DATBOX folder).
pub fn read_datbox(dir: &Path) -> Result<Deck> {
    let text = |name: &str| -> Result<(std::path::PathBuf, String)> {
        let p = dir.join(name);
        let t = std::fs::read_to_string(&p).map_err(|e| GkError::io(&p, e))?;
        Ok((p, t))
    };
    let (bp, b) = text("BODIES.DAT")?;
    let mut bodies = parse_bodies(&b).map_err(|(l, m)| GkError::parse(&bp, l, m))?;
    let (mp, m) = text("BULK_BEHAV.DAT")?;
    let (materials, gravity) = parse_bulk(&m).map_err(|(l, m)| GkError::parse(&mp, l, m))?;
    let (tp, t) = text("TACT_BEHAV.DAT")?;
    let (laws, see) = parse_tact(&t).map_err(|(l, m)| GkError::parse(&tp, l, m))?;
    if dir.join("DOF.INI").exists() {
        let (p, t) = text("DOF.INI")?;
        parse_dof(&t, &mut bodies).map_err(|(l, m)| GkError::parse(&p, l, m))?;
    }
    if dir.join("DRV_DOF.DAT").exists() {
        let (p, t) = text("DRV_DOF.DAT")?;
        parse_driven(&t, &mut bodies).map_err(|(l, m)| GkError::parse(&p, l, m))?;
    }
    for (i, body) in bodies.iter().enumerate() {
        if !materials.iter().any(|m| m.name == body.material) {
            return Err(GkError::parse(
                &bp,
                0,
                format!(
                    "body {}: material {} is not in BULK_BEHAV.DAT",
                    i + 1,
                    body.material
                ),
            ));
        }
    }
    Ok(Deck {
        bodies,
        materials,
        laws,
        see,
        gravity,
    })
}

/// The bodies' state from another DOF file (LMGC90's `OUTBOX/DOF.LAST` or `DOF.OUT.n`, in
/// DOF.INI's format), replacing what DOF.INI gave: to continue, or analyse, the state an
/// LMGC90 run reached. Every body of the file must be in the deck.
pub fn read_dof_into(deck: &mut Deck, dof: &Path) -> Result<()> {
    let t = std::fs::read_to_string(dof).map_err(|e| GkError::io(dof, e))?;
    parse_dof(&t, &mut deck.bodies).map_err(|(l, m)| GkError::parse(dof, l, m))
}

/// A parse failure: 1-based line and message.
type Failure = (usize, String);

fn fail<T>(line: usize, m: impl Into<String>) -> std::result::Result<T, Failure> {
    Err((line + 1, m.into()))
}

/// The 5 characters at columns `from..from+5`, trimmed.
fn name_at(line: &str, from: usize) -> Option<String> {
    columns(line, from, from + 5).map(|s| s.trim().to_string())
}

/// The 1-based number of an existing body on line `at` (0-based), read from column `from`
/// to 15 as LMGC90 reads it.
fn body_number(
    lines: &[&str],
    at: usize,
    from: usize,
    bodies: usize,
) -> std::result::Result<usize, Failure> {
    let n: usize = lines
        .get(at)
        .and_then(|l| columns(l, from, 15))
        .and_then(|s| s.trim().parse().ok())
        .ok_or((
            at + 1,
            format!("body number not at columns {}-15", from + 1),
        ))?;
    if n == 0 || n > bodies {
        return fail(at, format!("body {n} is not in BODIES.DAT"));
    }
    Ok(n)
}

/// BODIES.DAT: every `$bdyty` block.
pub fn parse_bodies(text: &str) -> std::result::Result<Vec<DeckBody>, Failure> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].starts_with("$bdyty") {
            i += 1;
            continue;
        }
        i += 1;
        let head = lines.get(i).copied().unwrap_or("");
        if columns(head, 1, 6) != Some("RBDY3") {
            return fail(i, "only RBDY3 bodies are read (3D rigid bodies)");
        }
        let mut body = DeckBody {
            material: String::new(),
            avrd: 0.0,
            inertia: [0.0; 3],
            node: [0.0; 3],
            displacement: [0.0; 6],
            velocity: [0.0; 6],
            frame: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            contactor: Contactor::Planx {
                color: String::new(),
                axes: [0.0; 3],
            },
            driven: Vec::new(),
        };
        let mut contactors = 0;
        i += 1;
        while i < lines.len() && !lines[i].starts_with("$$$$$$") {
            let l = lines[i];
            match columns(l, 1, 6) {
                Some("PLAIN") => {
                    body.material = name_at(l, 22).ok_or((i + 1, "no bulk law".to_string()))?;
                    body.avrd = keyed_real(l, "avrd=", 29)
                        .ok_or((i + 1, "avrd= not at columns 30-48".to_string()))?;
                    i += 1;
                    body.inertia = lines
                        .get(i)
                        .and_then(|l| read_triple(l, ["I1  =", "I2  =", "I3  ="]))
                        .ok_or((i + 1, "I1 = .. I3 = not at their columns".to_string()))?;
                }
                Some("NO6xx") => {
                    body.node = read_triple(l, ["coo1=", "coo2=", "coo3="]).ok_or((
                        i + 1,
                        "node coordinates not at columns 35:48, 56:69, 77:90".to_string(),
                    ))?;
                    // coo4..6 (rotations of the reference) follow; LMGC90 ignores them here.
                    if lines
                        .get(i + 1)
                        .is_some_and(|n| n.get(29..34) == Some("coo4="))
                    {
                        i += 1;
                    }
                }
                Some("POLYR") => {
                    contactors += 1;
                    let color = name_at(l, 22).ok_or((i + 1, "no colour".to_string()))?;
                    let nv = keyed_int(l, "nb_vertex=", 29, 7)
                        .ok_or((i + 1, "nb_vertex= not at columns 30-46".to_string()))?;
                    let nf = keyed_int(l, "nb_faces=", 50, 7)
                        .ok_or((i + 1, "nb_faces= not at columns 51-66".to_string()))?;
                    let (nv, nf) = (nv.max(0) as usize, nf.max(0) as usize);
                    if nv < 4 || nf < 4 || nv > limits::MAX_VERTICES || nf > limits::MAX_FACES {
                        return fail(i, format!("POLYR with {nv} vertices and {nf} faces"));
                    }
                    if i + nv + nf >= lines.len() {
                        return fail(i, "the file ends inside a POLYR");
                    }
                    let mut vertices = Vec::with_capacity(nv);
                    for k in 1..=nv {
                        vertices.push(
                            read_triple(lines[i + k], ["coo1=", "coo2=", "coo3="]).ok_or((
                                i + k + 1,
                                "vertex not at columns 35:48, 56:69, 77:90".to_string(),
                            ))?,
                        );
                    }
                    let mut faces = Vec::with_capacity(nf);
                    for k in 1..=nf {
                        let f = lines[i + nv + k];
                        let mut t = [0usize; 3];
                        for (j, at) in [29, 50, 71].into_iter().enumerate() {
                            let key = format!("ver{}=", j + 1);
                            let v = keyed_int(f, &key, at, 7).ok_or((
                                i + nv + k + 1,
                                format!("{key} not at columns {}-{}", at + 1, at + 12),
                            ))?;
                            if v < 1 || v as usize > nv {
                                return fail(i + nv + k, format!("vertex {v} out of 1..{nv}"));
                            }
                            t[j] = v as usize;
                        }
                        faces.push(t);
                    }
                    body.contactor = Contactor::Polyr {
                        color,
                        vertices,
                        faces,
                    };
                    i += nv + nf;
                }
                Some("PLANx") => {
                    contactors += 1;
                    let color = name_at(l, 22).ok_or((i + 1, "no colour".to_string()))?;
                    let axes = read_triple(l, ["axe1=", "axe2=", "axe3="])
                        .ok_or((i + 1, "axe1= .. axe3= not at their columns".to_string()))?;
                    body.contactor = Contactor::Planx { color, axes };
                }
                Some(t) if ["SPHER", "CYLND", "DNLYC", "PT3Dx", "POLYF", "POLYO"].contains(&t) => {
                    return fail(i, format!("{t} contactors are not supported"));
                }
                _ => {}
            }
            i += 1;
        }
        if i >= lines.len() {
            return fail(i - 1, "the file ends inside a body (no $$$$$$)");
        }
        if contactors != 1 || body.material.is_empty() {
            return fail(
                i,
                format!(
                    "body {} needs a PLAIN bulk element and exactly one contactor ({contactors})",
                    out.len() + 1
                ),
            );
        }
        out.push(body);
        i += 1;
    }
    if out.is_empty() {
        return fail(0, "no $bdyty block");
    }
    Ok(out)
}

/// BULK_BEHAV.DAT: gravity and the RIGID laws' densities.
pub fn parse_bulk(text: &str) -> std::result::Result<(Vec<Material>, [f64; 3]), Failure> {
    let lines: Vec<&str> = text.lines().collect();
    let mut gravity = [0.0; 3];
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if l.starts_with("$gravy") {
            let g = lines.get(i + 1).copied().unwrap_or("");
            let v =
                [("grv1=", 19), ("grv2=", 40), ("grv3=", 61)].map(|(k, at)| keyed_real(g, k, at));
            gravity = match v {
                [Some(x), Some(y), Some(z)] => [x, y, z],
                _ => return fail(i + 1, "grv1= .. grv3= not at their columns"),
            };
        } else if l.starts_with("$behav") {
            let b = lines.get(i + 1).copied().unwrap_or("");
            let name = name_at(b, 1).ok_or((i + 2, "no nickname".to_string()))?;
            let law = columns(b, 8, 38).map(str::trim).unwrap_or("");
            if law != "RIGID" {
                return fail(i + 1, format!("bulk law {law:?}: only RIGID is read"));
            }
            let density = keyed_real(b, "Umas=", 40)
                .filter(|d| *d > 0.0)
                .ok_or((i + 2, "Umas= (> 0) not at columns 41-59".to_string()))?;
            out.push(Material { name, density });
        }
    }
    Ok((out, gravity))
}

/// TACT_BEHAV.DAT: contact laws and see tables.
pub fn parse_tact(text: &str) -> std::result::Result<(Vec<ContactLaw>, Vec<SeeTable>), Failure> {
    let lines: Vec<&str> = text.lines().collect();
    let (mut laws, mut see) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i];
        if l.starts_with("$behav") {
            let b = lines.get(i + 1).copied().unwrap_or("");
            let name = name_at(b, 1).ok_or((i + 2, "no nickname".to_string()))?;
            let law = columns(b, 8, 38).map(str::trim).unwrap_or("").to_string();
            if !law.starts_with("IQS_CLB") && !law.starts_with("GAP_SGR_CLB") {
                return fail(
                    i + 1,
                    format!("contact law {law:?}: IQS_CLB and GAP_SGR_CLB are read"),
                );
            }
            let friction = keyed_real(b, "fric=", 40)
                .filter(|f| *f >= 0.0)
                .ok_or((i + 2, "fric= not at columns 41-59".to_string()))?;
            laws.push(ContactLaw {
                name,
                law,
                friction,
            });
            i += 2;
        } else if l.starts_with("$seety") {
            // The column header line, then one rule.
            let r = lines.get(i + 2).copied().unwrap_or("");
            let names: Option<Vec<String>> = (0..7).map(|k| name_at(r, 1 + 7 * k)).collect();
            let names = names
                .filter(|n| n.iter().all(|s| !s.is_empty()))
                .ok_or((i + 3, "see table names not at their columns".to_string()))?;
            let alert = columns(r, 54, 68)
                .and_then(parse_real)
                .filter(|a| *a >= 0.0)
                .ok_or((i + 3, "alert not at columns 55-68".to_string()))?;
            see.push(SeeTable {
                candidate: [names[0].clone(), names[1].clone(), names[2].clone()],
                law: names[3].clone(),
                antagonist: [names[4].clone(), names[5].clone(), names[6].clone()],
                alert,
            });
            i += 3;
        } else {
            i += 1;
        }
    }
    for s in &see {
        if !laws.iter().any(|l| l.name == s.law) {
            return fail(
                0,
                format!("see table names law {} that is not defined", s.law),
            );
        }
    }
    Ok((laws, see))
}

/// DOF.INI: each body's displacement, velocity and frame.
pub fn parse_dof(text: &str, bodies: &mut [DeckBody]) -> std::result::Result<(), Failure> {
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].starts_with("$bdyty") {
            i += 1;
            continue;
        }
        // LMGC90 reads the number at columns 9-15 here (read_in_dof).
        let n = body_number(&lines, i + 1, 8, bodies.len())?;
        let at = |k: usize| lines.get(i + 3 + k).copied().unwrap_or("");
        let keys = |c: char, from: usize| [0, 1, 2].map(|k| format!("{c}({})=", from + k));
        let triple = |k: usize, c: char, from: usize| {
            let key = keys(c, from);
            read_triple(at(k), [&key[0], &key[1], &key[2]]).ok_or((
                i + 4 + k,
                format!("{c}({from}) .. {c}({}) not at their columns", from + 2),
            ))
        };
        let b = &mut bodies[n - 1];
        let (x1, x2) = (triple(0, 'X', 1)?, triple(1, 'X', 4)?);
        let (v1, v2) = (triple(2, 'V', 1)?, triple(3, 'V', 4)?);
        b.displacement = [x1[0], x1[1], x1[2], x2[0], x2[1], x2[2]];
        b.velocity = [v1[0], v1[1], v1[2], v2[0], v2[1], v2[2]];
        b.frame = [triple(4, 'a', 1)?, triple(5, 'b', 1)?, triple(6, 'g', 1)?];
        i += 10;
    }
    Ok(())
}

/// DRV_DOF.DAT: each body's driven dofs.
pub fn parse_driven(text: &str, bodies: &mut [DeckBody]) -> std::result::Result<(), Failure> {
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        if !lines[i].starts_with("$bdyty") {
            i += 1;
            continue;
        }
        // ... and at columns 7-15 here (read_driven_dof).
        let n = body_number(&lines, i + 1, 6, bodies.len())?;
        i += 2;
        while i < lines.len() && !lines[i].starts_with("$$$$$$") {
            let l = lines[i];
            let kind = match columns(l, 1, 6) {
                Some("vlocy") => Some(DrivenKind::Velocity),
                Some("force") => Some(DrivenKind::Force),
                _ => None,
            };
            if let Some(kind) = kind {
                let dof: usize = columns(l, 8, 13)
                    .and_then(|s| s.trim().parse().ok())
                    .filter(|d| (1..=6).contains(d))
                    .ok_or((i + 1, "dof number (1-6) not at columns 9-13".to_string()))?;
                let v: Option<Vec<f64>> = (0..6)
                    .map(|k| columns(l, 14 + 15 * k, 28 + 15 * k).and_then(parse_real))
                    .collect();
                let v = v.ok_or((
                    i + 1,
                    "six values (ct amp omega phi rampi ramp) expected in 15-column fields"
                        .to_string(),
                ))?;
                bodies[n - 1].driven.push(DrivenDof {
                    kind,
                    dof,
                    ct: v[0],
                    amp: v[1],
                    omega: v[2],
                    phi: v[3],
                    rampi: v[4],
                    ramp: v[5],
                });
            }
            i += 1;
        }
    }
    Ok(())
}
