#!/bin/bash
# The fast kernel of ab6f955 with one optimisation taken out, built for the side-by-side
# timings kernel-*.md (not kept in the engine). Run from the repository root:
#   git worktree add target/ab-var ab6f955
#   verification/bench/ab/kernel-variants.sh      # writes target/ab-var/hvi-VARIANT
#   python3 verification/bench/ab.py target/release/hvi-dem target/ab-var/hvi-nodrift --size 1000000 --steps 300 --rounds 1
# (target/release/hvi-dem built at ab6f955 for those files; the stage list was timed with
# a wrapper that appends --kernel stages to the same binary.)
set -e
cd target/ab-var
export CARGO_TARGET_DIR="$PWD/target"
for v in nodrift nowatch nofold norenew unfused; do
  git checkout -q -- src/engine
  case $v in
    # the displacement test in the pass every step (no drift bound)
    nodrift) sed -i 's/let test_in_pass = !nl.surely_valid_after(2.0 \* nl.last_drift());/let test_in_pass = true;/' src/engine/fast.rs ;;
    # every bond measured at every break check, no listing in the bond stage
    nowatch) sed -i 's/match fast.watch.covering(drift) {/match None::<\&[u32]> {/; s/let bond = self.bond_stage_watching(fast, tally, drift);/let bond = self.bond_stage(tally);/' src/engine/fast.rs ;;
    # stage 7 at every step instead of folded into the next step's pass
    nofold) sed -i 's/        if last {$/        if true {/' src/engine/fast.rs ;;
    # the particles never moved in memory
    norenew) sed -i 's/fast::Fast::new(setup.renew_every)/fast::Fast::new(None)/' src/engine/mod.rs ;;
    # stages 1, 3's test and 4 as the stage list's three passes (the step's largest drift,
    # which the break watch needs, taken in a fourth pass over the velocities)
    unfused) sed -i 's/    fn initial_integrate(&mut self) {/    pub(super) fn initial_integrate(\&mut self) {/' src/engine/stages.rs
      python3 - <<'PY'
p='src/engine/fast.rs'; s=open(p).read()
s=s.replace("""        let (moved, drift) = self.integrate_test_clear(fast);
        self.step += 1;""","""        let clock = Instant::now();
        if std::mem::take(&mut fast.lagging) {
            self.final_integrate();
        }
        self.initial_integrate();
        let dt = self.dt;
        let drift = self.sys.vel.iter().map(|v| (v * dt).norm_squared()).fold(0.0f64, f64::max).sqrt();
        let moved = self.nl.needs_rebuild(&self.sys.pos);
        self.force_clear();
        fast.times.integrate += since(clock);
        self.step += 1;""")
open(p,'w').write(s)
PY
    ;;
  esac
  cargo build --release --bin hvi-dem
  cp target/release/hvi-dem hvi-$v
done
git checkout -q -- src/engine
