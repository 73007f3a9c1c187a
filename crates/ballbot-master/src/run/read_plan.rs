//! Which outputs the master reads after a step that no recorded row follows: those some input
//! takes before the component steps again. A sampled controller stepping every 8 base steps
//! needs the plant's tilt and encoders only before its own steps, so between them the master
//! reads just the wheel speeds the speed loops take at every step (docs/INTEROP.md, "What our
//! master reads, and when").
//!
//! Exact, not approximate: an input takes the output read after its source's latest step
//! before the input is set, and that read is the one planned here; so the values every
//! component sees, and the results, are those of reading every linked output after every step.

/// Plans with more phases than this (the least common multiple of the components' step
/// periods) read every linked output after every step instead.
pub const MAX_PHASES: usize = 1024;

/// The outputs to read, by component and by the phase `n % phases` of the base step `n` the
/// component has just stepped at.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadPlan {
    pub phases: usize,
    /// `reads[j][q]`: the positions among component `j`'s outputs to read after its step at a
    /// base step of phase `q`, ascending, each once.
    pub reads: Vec<Vec<Vec<usize>>>,
}

/// One connection: component `to` takes output `output` of component `from`.
#[derive(Clone, Copy, Debug)]
pub struct Feed {
    pub from: usize,
    pub output: usize,
    pub to: usize,
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The plan for components stepping every `every[i]` base steps, in list order within a base
/// step (Gauss-Seidel), wired by `feeds`. `in_order: false` (Jacobi: every component steps on
/// the outputs of the previous base step) reads every linked output after every step.
pub fn plan(every: &[usize], feeds: &[Feed], in_order: bool) -> ReadPlan {
    let lcm = every.iter().try_fold(1usize, |p, &e| {
        let e = e.max(1);
        let l = p / gcd(p, e) * e;
        (l <= MAX_PHASES).then_some(l)
    });
    let phases = match lcm {
        Some(p) if in_order => p,
        _ => 1,
    };
    let all = !in_order || lcm.is_none();
    let reads = (0..every.len())
        .map(|j| {
            (0..phases)
                .map(|q| {
                    let mut out: Vec<usize> = feeds
                        .iter()
                        .filter(|f| f.from == j)
                        .filter(|f| {
                            all || taken_before_next_step(
                                q,
                                j,
                                every[j].max(1),
                                f.to,
                                every[f.to].max(1),
                            )
                        })
                        .map(|f| f.output)
                        .collect();
                    out.sort_unstable();
                    out.dedup();
                    out
                })
                .collect()
        })
        .collect();
    ReadPlan { phases, reads }
}

/// Whether component `to` (stepping every `e_to`) sets its inputs after component `from`'s
/// step at a base step of phase `q` and before `from`'s next step, `e_from` base steps later:
/// later in the list at the same base step, at any base step in between, or earlier in the
/// list (or itself) at the base step of `from`'s next step.
fn taken_before_next_step(q: usize, from: usize, e_from: usize, to: usize, e_to: usize) -> bool {
    (0..=e_from).any(|d| {
        let in_window = match d {
            0 => to > from,
            d if d == e_from => to <= from,
            _ => true,
        };
        in_window && (q + d) % e_to == 0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The balance loop: controller every 8 steps, then speed loops and plant every step. The
    /// plant's outputs 0..12 feed the controller, 9..12 also the speed loops.
    fn balance() -> (Vec<usize>, Vec<Feed>) {
        let mut feeds = Vec::new();
        for output in 0..12 {
            feeds.push(Feed {
                from: 2,
                output,
                to: 0,
            });
        }
        for output in 9..12 {
            feeds.push(Feed {
                from: 2,
                output,
                to: 1,
            });
        }
        feeds.push(Feed {
            from: 0,
            output: 0,
            to: 1,
        });
        feeds.push(Feed {
            from: 1,
            output: 0,
            to: 2,
        });
        (vec![8, 1, 1], feeds)
    }

    #[test]
    fn the_plant_reads_what_the_controller_takes_only_before_its_steps() {
        let (every, feeds) = balance();
        let p = plan(&every, &feeds, true);
        assert_eq!(p.phases, 8);
        for q in 0..8 {
            // The controller steps first at base steps n % 8 == 0: it takes the plant's outputs
            // read at the step before (phase 7).
            let expected: Vec<usize> = if q == 7 {
                (0..12).collect()
            } else {
                (9..12).collect()
            };
            assert_eq!(p.reads[2][q], expected, "phase {q}");
            assert_eq!(
                p.reads[1][q],
                vec![0],
                "the plant takes the speed loops' output"
            );
        }
        // The controller's output is taken by the speed loops at every step until its next.
        assert_eq!(p.reads[0][0], vec![0]);
    }

    #[test]
    fn jacobi_and_too_many_phases_read_every_linked_output() {
        let (every, feeds) = balance();
        let all = plan(&every, &feeds, false);
        assert_eq!(all.phases, 1);
        assert_eq!(all.reads[2][0], (0..12).collect::<Vec<_>>());
        let coprime = plan(&[997, 991, 1], &feeds, true);
        assert_eq!(coprime.phases, 1);
        assert_eq!(coprime.reads[2][0], (0..12).collect::<Vec<_>>());
    }

    /// Against a direct simulation of the schedule: for every base step at which a consumer
    /// sets its inputs, the latest step of the source before it read the output it takes.
    #[test]
    fn every_input_finds_its_output_read_after_the_sources_latest_step() {
        let cases: Vec<Vec<usize>> = vec![
            vec![1, 1, 1],
            vec![8, 1, 1],
            vec![1, 8, 1],
            vec![1, 1, 8],
            vec![2, 3, 4],
            vec![4, 2, 6],
            vec![5, 1, 3],
        ];
        for every in cases {
            let n = every.len();
            let mut feeds = Vec::new();
            for from in 0..n {
                for to in 0..n {
                    // Self-feeds too: an explicit connection may close a loop on one FMU.
                    feeds.push(Feed {
                        from,
                        output: to,
                        to,
                    });
                }
            }
            let p = plan(&every, &feeds, true);
            // read_at[from][output] = the base step whose read last refreshed it.
            let mut read_at = vec![vec![None::<usize>; n]; n];
            let mut stepped_at = vec![None::<usize>; n];
            for step in 0..3 * p.phases {
                for c in 0..n {
                    if step % every[c] != 0 {
                        continue;
                    }
                    for f in feeds.iter().filter(|f| f.to == c) {
                        // What it takes must have been read after the source's latest step.
                        assert_eq!(
                            read_at[f.from][f.output], stepped_at[f.from],
                            "every {every:?}: {c} at step {step} takes output {} of {}",
                            f.output, f.from
                        );
                    }
                    stepped_at[c] = Some(step);
                    for &o in &p.reads[c][step % p.phases] {
                        read_at[c][o] = Some(step);
                    }
                }
            }
        }
    }
}
