// reactdem chemistry: the checkpoint fields of a speciated solution (common/archive.hpp), so that a
// kinetic cell or a reactive transport resumed from a checkpoint continues bit for bit.
//
// What is kept: the converged unknowns (ln m, log gamma, I, ln a_w, water, phase transfers), the
// input they solve (the warm start's predictor steps from it), the predictor's Newton Jacobian and
// the molalities and balance sums of the last species evaluation (the predictor's right-hand side
// reads them, speciation.cpp total_change), and under the Pitzer model the outer iteration's
// ln gamma and ln a_w. What is not: the
// conditions (log K at T, P and I) and the Newton buffers, which the next speciation recomputes
// from T, P and I alone (pure functions: the same bits), and the LU factors, refactorised from
// the kept Jacobian before each use.
#pragma once
#include "chem/speciation.hpp"
#include "common/archive.hpp"

namespace rd::chem {

template <class A, class S> void io_aqueous_state(A& a, S& st) {
  a.io("aq.ln_m", st.ln_m);
  a.io("aq.log_gamma", st.log_gamma);
  a.io("aq.ionic_strength", st.ionic_strength);
  a.io("aq.ln_aw", st.ln_aw);
  a.io("aq.water_kg", st.water_kg);
  a.io("aq.xi", st.xi);
  a.io("aq.solved_totals", st.solved_totals);
  a.io("aq.solved_water", st.solved_water);
  a.io("aq.solved_charge", st.solved_charge);
  a.io("aq.iterations", st.iterations);
  a.io("aq.valid", st.valid);
  a.io("aq.jacobian", st.work.J);
  a.io("aq.last_molalities", st.work.m);
  a.io("aq.last_sums", st.work.sums);
  a.io("aq.pitzer_ln_gamma", st.work.pz_lng);
  a.io("aq.pitzer_ln_aw", st.work.pz_ln_aw);
}

}  // namespace rd::chem
