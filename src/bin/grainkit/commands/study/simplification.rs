//! `grainkit study simplification`: the simplification comparison's comparison on the 16 built-in NIST particles
//! (or a directory of anm files), with MeshLab through pymeshlab when asked and available.

use grainkit::mesh::io::{read_mesh, write_mesh, WriteOptions};
use grainkit::mesh::TriMesh;
use grainkit::sh::{anm, eval::ShSurface, mesh::dense_mesh};
use grainkit::study::simplification::{
    best_by_faces, run, standard_methods, summarize, Grain, Method, Simplifier,
};
use grainkit::GkError;
use serde_json::json;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::NIST;

/// MeshLab's quadric edge collapse (its defaults, preserve topology on) over every dense
/// mesh in argv[1] to every face count in argv[2], written next to them.
const MESHLAB_SCRIPT: &str = r#"
import glob, os, sys
import pymeshlab
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.ply"))):
    for t in sys.argv[2].split(","):
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(f)
        ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(t), preservetopology=True)
        ms.save_current_mesh(f[:-4] + "_meshlab_" + t + ".obj")
"#;

pub struct Args {
    pub anm_dir: Option<PathBuf>,
    pub resolution: usize,
    pub faces: Vec<usize>,
    pub meshlab: bool,
    pub json: bool,
}

fn grains(args: &Args) -> Result<Vec<Grain>, GkError> {
    let mut sources: Vec<(String, String)> = Vec::new();
    match &args.anm_dir {
        None => sources.extend(NIST.iter().map(|(n, t)| (n.to_string(), t.to_string()))),
        Some(dir) => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
                .map_err(|e| GkError::Io {
                    path: dir.clone(),
                    source: e,
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.contains("anm") && n.ends_with(".dat"))
                })
                .collect();
            files.sort();
            for p in files {
                let text = std::fs::read_to_string(&p).map_err(|e| GkError::Io {
                    path: p.clone(),
                    source: e,
                })?;
                let name = p.file_stem().and_then(|n| n.to_str()).unwrap_or("grain");
                sources.push((name.to_string(), text));
            }
        }
    }
    if sources.is_empty() {
        return Err(GkError::InvalidArgument("no anm files found".into()));
    }
    sources
        .into_iter()
        .map(|(name, text)| {
            let surface = ShSurface::new(anm::parse(&text, Path::new(&name))?);
            let dense = dense_mesh(&surface, args.resolution)?;
            Ok(Grain {
                name,
                surface,
                dense,
            })
        })
        .collect()
}

/// MeshLab's meshes by (grain, faces), or why there are none.
fn meshlab(grains: &[Grain], faces: &[usize]) -> Result<HashMap<(String, usize), TriMesh>, String> {
    let dir = std::env::temp_dir().join(format!("grainkit-study-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let result = (|| {
        for g in grains {
            write_mesh(
                dir.join(format!("{}.ply", g.name)),
                &g.dense,
                &WriteOptions::default(),
            )
            .map_err(|e| e.to_string())?;
        }
        let list = faces
            .iter()
            .map(|f| f.to_string())
            .collect::<Vec<_>>()
            .join(",");
        let out = std::process::Command::new("python3")
            .args(["-c", MESHLAB_SCRIPT])
            .arg(&dir)
            .arg(&list)
            .output()
            .map_err(|e| format!("python3: {e}"))?;
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            return Err(format!(
                "pymeshlab failed: {}",
                err.lines().last().unwrap_or("")
            ));
        }
        let mut map = HashMap::new();
        for g in grains {
            for &f in faces {
                let p = dir.join(format!("{}_meshlab_{f}.obj", g.name));
                map.insert(
                    (g.name.clone(), f),
                    read_mesh(&p).map_err(|e| e.to_string())?,
                );
            }
        }
        Ok(map)
    })();
    let _ = std::fs::remove_dir_all(&dir);
    result
}

pub fn simplification(args: Args) -> Result<(), GkError> {
    let grains = grains(&args)?;
    let mut methods = standard_methods();
    let (external, meshlab_note) = if args.meshlab {
        match meshlab(&grains, &args.faces) {
            Ok(m) => {
                methods.insert(
                    0,
                    Method {
                        name: "meshlab-qec".into(),
                        simplifier: Simplifier::External,
                    },
                );
                (
                    m,
                    "pymeshlab meshing_decimation_quadric_edge_collapse".to_string(),
                )
            }
            Err(e) => (HashMap::new(), format!("unavailable: {e}")),
        }
    } else {
        (HashMap::new(), "not run (pass --meshlab)".to_string())
    };
    let lookup = |g: &str, _m: &str, f: usize| external.get(&(g.to_string(), f)).cloned();
    let rows = run(&grains, &methods, &args.faces, &lookup)?;
    let summary = summarize(&rows);
    let best = best_by_faces(&summary);
    if args.json {
        let v = json!({
            "grains": grains.len(),
            "dense_faces": grains[0].dense.face_count(),
            "meshlab": meshlab_note,
            "descriptors": ["volume", "area", "sphericity", "convexity", "obb_ac", "obb_bc"],
            "summary": summary.iter().map(|s| json!({
                "method": s.method, "faces": s.faces, "grains": s.grains,
                "mean_abs_error": s.mean_abs_error, "descriptor_error": s.descriptor_error,
                "mean_hausdorff": s.mean_hausdorff})).collect::<Vec<_>>(),
            "best": best.iter().map(|(f, m)| json!({"faces": f, "method": m})).collect::<Vec<_>>(),
            "rows": rows.iter().map(|r| json!({
                "grain": r.grain, "method": r.method, "faces": r.faces, "mesh_faces": r.mesh_faces,
                "volume": r.volume, "area": r.area, "sphericity": r.sphericity,
                "convexity": r.convexity, "obb_ac": r.obb_ac, "obb_bc": r.obb_bc,
                "hausdorff": r.hausdorff})).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
        return Ok(());
    }
    println!(
        "the simplification comparison simplification study: {} grains, dense meshes of {} faces; MeshLab: {}",
        grains.len(),
        grains[0].dense.face_count(),
        meshlab_note
    );
    println!("mean |simplified/dense − 1| (%) and mean Hausdorff (% of the diagonal)");
    println!(
        "{:<22} {:>5} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9}",
        "method", "faces", "volume", "area", "spher.", "convex", "A/C", "B/C", "mean", "Hausdorff"
    );
    for s in &summary {
        let e = s.mean_abs_error.map(|x| 100.0 * x);
        println!(
            "{:<22} {:>5} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3} {:>9.3}",
            s.method,
            s.faces,
            e[0],
            e[1],
            e[2],
            e[3],
            e[4],
            e[5],
            100.0 * s.descriptor_error,
            100.0 * s.mean_hausdorff
        );
    }
    for (f, m) in best {
        println!("best at {f} faces: {m}");
    }
    Ok(())
}
