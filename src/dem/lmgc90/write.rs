//! A [`Deck`] as a DATBOX folder in the layout of LMGC90's pre-processor
//! (`pylmgc90.pre.writeDatbox`): the same keywords, header lines, `$$$$$$` separators and
//! columns, so that LMGC90's fixed-column readers take every field where they look for it.
//! Each file is written atomically.

use super::format::{name5, real, triple_line, Exp};
use super::{Contactor, Deck, DeckBody, DrivenKind};
use crate::error::{GkError, Result};
use crate::mesh::io::write_atomic;
use std::io::Write;
use std::path::Path;

/// The files of a DATBOX, in the order they are written.
pub const FILES: [&str; 7] = [
    "BODIES.DAT",
    "BULK_BEHAV.DAT",
    "TACT_BEHAV.DAT",
    "DOF.INI",
    "DRV_DOF.DAT",
    "Vloc_Rloc.INI",
    "POSTPRO.DAT",
];

/// Write every file of the deck into `dir` (created if missing).
pub fn write_datbox(deck: &Deck, dir: &Path) -> Result<()> {
    check(deck)?;
    std::fs::create_dir_all(dir).map_err(|e| GkError::io(dir, e))?;
    write_atomic(&dir.join("BODIES.DAT"), |w| bodies(w, deck))?;
    write_atomic(&dir.join("BULK_BEHAV.DAT"), |w| bulk(w, deck))?;
    write_atomic(&dir.join("TACT_BEHAV.DAT"), |w| tact(w, deck))?;
    write_atomic(&dir.join("DOF.INI"), |w| dof(w, deck))?;
    write_atomic(&dir.join("DRV_DOF.DAT"), |w| driven(w, deck))?;
    write_atomic(&dir.join("Vloc_Rloc.INI"), vloc_rloc)?;
    write_atomic(&dir.join("POSTPRO.DAT"), |w| writeln!(w, "{:<30}", "END"))
}

/// What the fixed columns can hold: names of 5 characters, laws of 30, counts of 7 digits,
/// finite values.
fn check(deck: &Deck) -> Result<()> {
    let bad = |m: String| Err(GkError::InvalidArgument(format!("LMGC90 deck: {m}")));
    let name_ok = |s: &str| !s.is_empty() && s.len() <= 5 && s.is_ascii() && !s.contains(' ');
    if deck.bodies.len() > 9_999_999 {
        return bad(format!("{} bodies (at most 9,999,999)", deck.bodies.len()));
    }
    for (i, b) in deck.bodies.iter().enumerate() {
        let finite = b
            .node
            .iter()
            .chain(&b.displacement)
            .chain(&b.velocity)
            .chain(b.frame.iter().flatten())
            .chain(&b.inertia)
            .chain(std::iter::once(&b.avrd))
            .all(|x| x.is_finite());
        if !finite || !name_ok(&b.material) || !name_ok(b.color()) {
            return bad(format!(
                "body {} has a non-finite value or a material/colour name that is not 1-5 \
                 characters",
                i + 1
            ));
        }
        if let Contactor::Polyr {
            vertices, faces, ..
        } = &b.contactor
        {
            if vertices.len() > 9_999_999 || faces.len() > 9_999_999 {
                return bad(format!("body {} has too many vertices or faces", i + 1));
            }
            if faces
                .iter()
                .flatten()
                .any(|&v| v == 0 || v > vertices.len())
            {
                return bad(format!("body {} has a face index out of range", i + 1));
            }
        }
        if b.driven.iter().any(|d| !(1..=6).contains(&d.dof)) {
            return bad(format!("body {} drives a dof outside 1..6", i + 1));
        }
    }
    for m in &deck.materials {
        if !name_ok(&m.name) || !m.density.is_finite() {
            return bad(format!("material {:?}", m.name));
        }
    }
    for l in &deck.laws {
        if !name_ok(&l.name) || l.law.len() > 30 || !l.friction.is_finite() {
            return bad(format!("contact law {:?}", l.name));
        }
    }
    Ok(())
}

fn bodies(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    for (i, b) in deck.bodies.iter().enumerate() {
        body(w, i + 1, b)?;
    }
    writeln!(w, "      ")
}

fn body(w: &mut dyn Write, n: usize, b: &DeckBody) -> std::io::Result<()> {
    let e = Exp::Upper;
    writeln!(w, "$bdyty\n RBDY3{n:>7}\n$blmty")?;
    writeln!(
        w,
        " PLAIN{:>7}  behav  {}  avrd={}",
        1,
        name5(&b.material),
        real(b.avrd, e)
    )?;
    writeln!(
        w,
        "{}",
        triple_line("", ["I1  =", "I2  =", "I3  ="], b.inertia, e, "")
    )?;
    writeln!(w, "$nodty")?;
    let lead = format!(" NO6xx{:>7}", 1);
    writeln!(
        w,
        "{}",
        triple_line(&lead, ["coo1=", "coo2=", "coo3="], b.node, e, "  ")
    )?;
    writeln!(
        w,
        "{}",
        triple_line("", ["coo4=", "coo5=", "coo6="], [0.0; 3], e, "  ")
    )?;
    writeln!(w, "{:<72}", "$tacty")?;
    match &b.contactor {
        Contactor::Polyr {
            color,
            vertices,
            faces,
        } => {
            writeln!(
                w,
                " POLYR{:>7}  color  {}  nb_vertex={:>7}    nb_faces={:>7}",
                1,
                name5(color),
                vertices.len(),
                faces.len()
            )?;
            for v in vertices {
                writeln!(
                    w,
                    "{}",
                    triple_line("", ["coo1=", "coo2=", "coo3="], *v, e, "")
                )?;
            }
            for f in faces {
                writeln!(
                    w,
                    "{:<29}ver1={:>7}         ver2={:>7}         ver3={:>7}",
                    "", f[0], f[1], f[2]
                )?;
            }
        }
        Contactor::Planx { color, axes } => {
            let lead = format!(" PLANx{:>7}  color  {}", 1, name5(color));
            writeln!(
                w,
                "{}",
                triple_line(&lead, ["axe1=", "axe2=", "axe3="], *axes, e, "")
            )?;
        }
    }
    writeln!(w, "$$$$$$")
}

/// The comment block that opens pylmgc90's BULK_BEHAV.DAT.
const BULK_HEADER: &str = "\
! File BEHAVIOUR

!                                                                       
! The symbol   '$'       preceeds a keyword used in scanning files.   
!                                                                       
! The symbol   'behav'   stands for the nickname of a bulk or         
! contact behaviour law, character(LEN=5).                              
!                                                                       
! The symbol   'lawty'   stands for the name of a bulk or             
! contact behaviour law, character(LEN=30).                             
!                                                                       
! The symbol   'seety'   stands for description of a candidate   
! 'cdbdy' type of body, 'cdtac' type of contactor, 'cdcol' color  
! ready to meet with the contact behaviour law 'behav' an antagonist 
! 'anbdy' type of body, 'antac' type of contactor, 'ancol' color.  
!                                                                       
! Candidate antagonist objects are considered only within some distance 
! 'alert'.                                                            
!                                                                       
! STANDARD PACKAGE of bulk or contact behaviour laws                    
!                                                                       
! 123456789012345678901234567890:                                       
!                               :                                       
! bulk behaviour                :                                       
!                               :                                       
!
                                                                        ";

fn bulk(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    let e = Exp::Lower;
    let g = deck.gravity;
    writeln!(w, "{BULK_HEADER}")?;
    writeln!(w, "$gravy  ")?;
    writeln!(
        w,
        "{:<19}grv1={}  grv2={}  grv3={}",
        "",
        real(g[0], e),
        real(g[1], e),
        real(g[2], e)
    )?;
    for m in &deck.materials {
        writeln!(w, "$behav  lawty")?;
        writeln!(
            w,
            " {}  {:<30}  Umas={}",
            name5(&m.name),
            "RIGID",
            real(m.density, e)
        )?;
    }
    writeln!(w, "      ")
}

fn tact(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    let e = Exp::Lower;
    writeln!(w)?;
    for l in &deck.laws {
        writeln!(w, "$behav ")?;
        writeln!(
            w,
            " {}  {:<30}  fric={}",
            name5(&l.name),
            l.law,
            real(l.friction, e)
        )?;
        writeln!(w, "      ")?;
    }
    for s in &deck.see {
        writeln!(w, "$seety")?;
        writeln!(
            w,
            " cdbdy  cdtac  cdcol  behav  anbdy  antac  ancol       alert"
        )?;
        let names: Vec<String> = s
            .candidate
            .iter()
            .chain(std::iter::once(&s.law))
            .chain(&s.antagonist)
            .map(|n| name5(n))
            .collect();
        writeln!(w, " {}      {}", names.join("  "), real(s.alert, e))?;
        writeln!(w, "      ")?;
    }
    writeln!(w, "      ")
}

fn steps_header(w: &mut dyn Write, title: &str) -> std::io::Result<()> {
    writeln!(w, "\n! {title}\n")?;
    writeln!(
        w,
        "$steps{:>7}{:<16}time={}\n",
        0,
        "",
        real(0.0, Exp::Double)
    )?;
    writeln!(
        w,
        "!-----------------------------------------------------------------------"
    )
}

fn dof(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    let e = Exp::Lower;
    steps_header(w, "DOF")?;
    for (i, b) in deck.bodies.iter().enumerate() {
        writeln!(w, "$bdyty\n RBDY3  {:>7}\n$nodty", i + 1)?;
        let x = &b.displacement;
        let v = &b.velocity;
        let lead = format!(" NO6xx{:>7}", 1);
        let keys = |c: char, from: usize| [0, 1, 2].map(|k| format!("{c}({})=", from + k));
        let line = |lead: &str, c: char, from: usize, v: [f64; 3], tail: &str| {
            let k = keys(c, from);
            triple_line(lead, [&k[0], &k[1], &k[2]], v, e, tail)
        };
        writeln!(w, "{}", line(&lead, 'X', 1, [x[0], x[1], x[2]], ""))?;
        writeln!(w, "{}", line("", 'X', 4, [x[3], x[4], x[5]], ""))?;
        writeln!(w, "{}", line("", 'V', 1, [v[0], v[1], v[2]], "  "))?;
        writeln!(w, "{}", line("", 'V', 4, [v[3], v[4], v[5]], ""))?;
        for (c, axis) in ['a', 'b', 'g'].iter().zip(&b.frame) {
            writeln!(w, "{}", line("", *c, 1, *axis, ""))?;
        }
        writeln!(w, "$$$$$$")?;
    }
    writeln!(w, "      ")
}

fn driven(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    let e = Exp::Lower;
    writeln!(w, "! DOF")?;
    for (i, b) in deck.bodies.iter().enumerate() {
        if b.driven.is_empty() {
            continue;
        }
        writeln!(w, "$bdyty\n RBDY3{:>7}\n$nodty\n NO6xx{:>7}", i + 1, 1)?;
        writeln!(
            w,
            "$dofty  numbr [CT......+......AMP..*..cos.(..OMEGA.*.time.+.PHI..)]...*...\
             [RAMPI.....+.....RAMP.*.time]"
        )?;
        let mut dofs = b.driven.clone();
        dofs.sort_by_key(|d| d.dof);
        for d in &dofs {
            let kind = match d.kind {
                DrivenKind::Velocity => "vlocy",
                DrivenKind::Force => "force",
            };
            let values: String = [d.ct, d.amp, d.omega, d.phi, d.rampi, d.ramp]
                .iter()
                .map(|&x| format!(" {}", real(x, e)))
                .collect();
            writeln!(w, " {kind}{:>7}{values}", d.dof)?;
        }
        writeln!(w, "$$$$$$\n")?;
    }
    writeln!(w, "      ")
}

fn vloc_rloc(w: &mut dyn Write) -> std::io::Result<()> {
    steps_header(w, "Vloc_Rloc")?;
    writeln!(w, "      ")
}
