//! `subdepth constants`: Table 1 / Table 7 for any scheme, in either mode.

use crate::args::{ConstantsArgs, WhichArg};
use crate::output::{print_json, print_scheme};
use crate::progress::drive;
use subdepth_core::Job;
use subdepth_core::Mode;
use subdepth_core::request::{ConstantsReport, ConstantsRequest};

pub(crate) fn run(a: &ConstantsArgs) -> Result<(), String> {
    let req = ConstantsRequest {
        scheme: a.scheme.spec()?,
        k0: Some(a.k0),
        mode: Some(a.mode.into()),
        which: Some(a.which.into()),
    };
    let (mut job, info, _, k0) = req.start().map_err(|e| e.to_string())?;
    drive("walking residue classes", |b| job.step(b));
    let report = ConstantsReport::new(info, k0, job.result().expect("finished")).with_rate();
    if a.json {
        print_json(&report)?;
    } else {
        print_human(&report, a.which);
    }
    Ok(())
}

fn print_human(r: &ConstantsReport, which: WhichArg) {
    print_scheme(&r.scheme);
    let how = match r.mode {
        Mode::Sound => {
            "sound: norms of the true difference operator (eq. 15 on the eq-7 mask d); FG = F·G"
        }
        Mode::Paper => {
            "paper: as published (eq. 15 on the eq-4 mask; FG = shared-j max of Table 7)"
        }
    };
    println!("mode: {how}");
    if which != WhichArg::Surface {
        print_curves(r);
    }
    if which != WhichArg::Curve {
        print_surfaces(r);
    }
}

fn print_curves(r: &ConstantsReport) {
    println!();
    println!("Curves (Lemma 1, eq. 15) [{} mode]", r.mode);
    println!("{:>4}  {:>12}  exact", "k0", "D_k0");
    for c in &r.curve {
        println!("{:>4}  {:>12.5}  {}", c.k0, c.d.value(), c.d);
    }
    match r.first_contractive.curve {
        Some(k) => println!("D_k0 < 1 first at k0 = {k}: error bounds and depth exist."),
        None => println!(
            "no D_k0 < 1 for k0 ≤ {}: no bound from these constants.",
            r.k0
        ),
    }
    if let Some(b) = &r.rate {
        crate::output::print_rate(b, r.mode);
    }
}

fn print_surfaces(r: &ConstantsReport) {
    println!();
    println!("Surfaces (Lemma 2, eqs. 21-22) [{} mode]", r.mode);
    println!(
        "{:>4}  {:>10}  {:>10}  {:>10}  FG exact",
        "k0", "F_k0", "G_k0", "FG"
    );
    for c in &r.surface {
        println!(
            "{:>4}  {:>10.5}  {:>10.5}  {:>10.5}  {}",
            c.k0,
            c.f.value(),
            c.g.value(),
            c.fg.value(),
            c.fg
        );
    }
    match r.first_contractive.surface {
        Some(k) => println!("FG < 1 first at k0 = {k}."),
        None => println!("no FG < 1 for k0 ≤ {}.", r.k0),
    }
}
