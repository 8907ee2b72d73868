/* qc_dp5.c: the model-independent entry points of the Dormand-Prince 5(4) lane kernels.
 *
 * Plain C99 (see qc_dp5_core.h): the checks before a step and the finish of a
 * step whose stages the caller computed (an arbitrary right-hand side).
 */
#include "quartercar.h"
#include "qc_dp5_core.h"

int64_t quartercar_dp5_lanes_size(void) { return (int64_t)sizeof(qc_dp5_lanes); }

int64_t quartercar_dp5_prepare(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] == QC_DP5_NONE) top_of_step(s, i);
        events += pending(s, i);
    }
    return events;
}

int64_t quartercar_dp5_finish(qc_dp5_lanes *s) {
    int64_t i, events = 0;
    for (i = 0; i < s->n_lanes; ++i) {
        if (s->event[i] != QC_DP5_NONE) continue;
        finish_step(s, i, s->n_states, 0, 0);
        events += pending(s, i);
    }
    return events;
}
