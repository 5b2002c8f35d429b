//! `coopdyn pairs`.

use coopdyn_runtime::model::Distribution;

pub fn run() -> Result<(), String> {
    for p in coopdyn_generated::PAIRS {
        let m = p.model();
        let dofs: Vec<String> = m.arms.iter().map(|a| a.joints.len().to_string()).collect();
        let dist = match m.distribution {
            Distribution::MasterSlave => "master_slave".to_string(),
            Distribution::Weighted { c } => {
                let c: Vec<String> = c.iter().map(|x| x.to_string()).collect();
                format!("weighted c = [{}]", c.join(", "))
            }
            Distribution::Orthogonal => "orthogonal".to_string(),
            Distribution::NoSqueeze => "no_squeeze".to_string(),
        };
        super::print_line(&format!(
            "{}\tjoints {}\t{}\t{}",
            m.name,
            dofs.join("+"),
            if m.planar { "planar" } else { "spatial" },
            dist
        ))?;
    }
    Ok(())
}
