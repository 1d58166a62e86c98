// Grey relational analysis of the factors that vary (docs/SPEC.md section 6), for the
// page and its worker (no DOM here).

import { graSequences } from './pkg/cablestab_wasm.js';
import { errorMessage } from './state.js';

/**
 * Grey relational analysis of the factors that vary: the core refuses a constant
 * sequence (it has no min-max normalisation), so a constant factor is left out and
 * named in `constant`; a constant reference leaves nothing to relate (`referenceConstant`).
 */
export function graOfVarying(reference, comparisons, factors, zeta) {
  let keep = factors.map((_, i) => i);
  for (;;) {
    try {
      const r = graSequences(reference, keep.map((i) => comparisons[i]), { zeta });
      return { factors: keep.map((i) => factors[i]), degrees: r.degrees, ranks: r.ranks, constant: factors.filter((_, i) => !keep.includes(i)) };
    } catch (e) {
      const m = /comparison (\d+) is constant/.exec(errorMessage(e));
      if (/reference is constant/.test(errorMessage(e))) return { referenceConstant: true, constant: [] };
      if (!m || keep.length <= 1) throw e;
      keep = keep.filter((_, k) => k !== Number(m[1]) - 1);
    }
  }
}

