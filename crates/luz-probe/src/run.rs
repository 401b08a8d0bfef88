//! Drawing every region's samples and running them on the adapter, stage by stage.

use luz_render::probe::functions::{FunctionInput, ProbeLights, ProbeStage, run_functions};
use luz_render::{Gpu, RenderError};

use crate::compare::{CaseReport, compare};
use crate::expected::expected;
use crate::lights::all_kinds;
use crate::region::Region;
use crate::regions::regions;
use crate::sampling::Rng;

/// The samples of every region, drawn from `seed` (each region its own stream).
fn draw(regions: &[Region], n: usize, seed: u64) -> Vec<Vec<FunctionInput>> {
    regions
        .iter()
        .enumerate()
        .map(|(i, region)| {
            let mut r = Rng(seed.wrapping_mul(0x1000_0000_01b3) ^ ((i as u64 + 1) << 32));
            (0..n).map(|_| region.draw(&mut r)).collect()
        })
        .collect()
}

/// Runs every region in `stage`: the regions of the single functions in one pass (compiled
/// with one light of each kind and fog), each `shadeFragment` region in a pass with its lights.
fn run_stage(
    gpu: &Gpu,
    stage: ProbeStage,
    regions: &[Region],
    inputs: &[Vec<FunctionInput>],
) -> Result<Vec<CaseReport>, RenderError> {
    let all_kinds = all_kinds();
    let mut passes: Vec<(&ProbeLights, Vec<usize>)> = vec![(&all_kinds, Vec::new())];
    for (i, region) in regions.iter().enumerate() {
        match &region.lights {
            Some(l) => passes.push((l, vec![i])),
            None => passes[0].1.push(i),
        }
    }
    let mut reports = Vec::new();
    for (lights, members) in passes {
        let samples: Vec<FunctionInput> = members
            .iter()
            .flat_map(|&i| inputs[i].iter().copied())
            .collect();
        let got = run_functions(gpu, stage, lights, &samples)?;
        let mut at = 0;
        for &i in &members {
            let mut report = CaseReport::new(&regions[i], stage);
            for x in &inputs[i] {
                let want = expected(x, lights);
                report.add(x, compare(regions[i].function, &got[at], &want));
                at += 1;
            }
            reports.push(report);
        }
    }
    Ok(reports)
}

/// Every case: each region of each function, `samples` samples drawn from `seed`, in each
/// stage, compared sample by sample.
pub fn run(gpu: &Gpu, samples: usize, seed: u64) -> Result<Vec<CaseReport>, RenderError> {
    let regions = regions();
    let inputs = draw(&regions, samples, seed);
    let mut reports = Vec::new();
    for stage in ProbeStage::ALL {
        reports.extend(run_stage(gpu, stage, &regions, &inputs)?);
    }
    Ok(reports)
}
