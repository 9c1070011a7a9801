/* Instructions per call of ade_traj_plan and ade_traj_sample on the emulated Cortex-M4F (QEMU
 * mps2-an386, -icount: see icount.c for the counting).
 *
 * Cases (a fixed LCG, the same in every build), left arm, the model's limits: "rest" (rest to rest,
 * goals uniform within the joint limits), "moving" (a start with velocity and acceleration: the
 * state of another rest-to-rest plan sampled at a random time, then a new goal: re-planning in
 * the middle of a move). Sampling: 64 times spread over each plan. The stack is the static
 * analysis of the object (-fstack-usage, tests/firmware/fwbuild.py). Prints
 *   ICOUNT <name> <calls> <mean instructions> <max instructions>
 */
#include <stdint.h>
#include <stdio.h>

#include "ade_arm.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_MASK 0xFFFFFFu
#define N_PLANS 150
#define N_SAMPLES 64

static uint32_t rng_state = 4242u;

static double uniform(double a, double b)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return a + (b - a) * (double)(rng_state >> 8) / 16777216.0;
}

static uint32_t now(void) { return SYST_CVR; }
static uint32_t ticks(uint32_t t0, uint32_t t1) { return (t0 - t1) & SYST_MASK; }

typedef struct {
    const char *name;
    uint64_t sum;
    uint32_t max;
    int n;
} stat;

static uint32_t overhead;

static void record(stat *s, uint32_t t)
{
    t = t > overhead ? t - overhead : 0u;
    s->sum += t;
    s->max = t > s->max ? t : s->max;
    s->n += 1;
}

static ade_traj traj, prev;

int main(void)
{
    stat st[3] = {{"ade_traj_plan_rest", 0, 0, 0}, {"ade_traj_plan_moving", 0, 0, 0}, {"ade_traj_sample", 0, 0, 0}};
    ade_traj_limits lim;
    ade_real q0[4], qd0[4], qdd0[4], goal[4], q[4], qd[4], qdd[4];
    const ade_real zero[4] = {ADE_REAL(0.0), ADE_REAL(0.0), ADE_REAL(0.0), ADE_REAL(0.0)};
    uint32_t t0, t1, best = SYST_MASK;
    int k, i, m, fails = 0;
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = 5u;
    for (k = 0; k < 16; ++k) {
        t0 = now();
        t1 = now();
        best = ticks(t0, t1) < best ? ticks(t0, t1) : best;
    }
    overhead = best;
    fails += ade_traj_limits_of(ADE_LEFT, &lim) != ADE_OK;
    for (k = 0; k < N_PLANS; ++k) {
        for (i = 0; i < 4; ++i) {
            q0[i] = (ade_real)uniform((double)lim.q_min[i], (double)lim.q_max[i]);
            goal[i] = (ade_real)uniform((double)lim.q_min[i], (double)lim.q_max[i]);
        }
        t0 = now(); fails += ade_traj_plan(&lim, q0, zero, zero, goal, &prev) != ADE_OK; t1 = now();
        record(&st[0], ticks(t0, t1));
        /* re-plan from the middle of that move towards a new goal */
        fails += ade_traj_sample(&prev, (ade_real)uniform(0.0, (double)prev.duration), q0, qd0, qdd0) != ADE_OK;
        for (i = 0; i < 4; ++i) {
            goal[i] = (ade_real)uniform((double)lim.q_min[i] * 0.8, (double)lim.q_max[i] * 0.8);
        }
        t0 = now(); m = ade_traj_plan(&lim, q0, qd0, qdd0, goal, &traj) != ADE_OK; t1 = now();
        if (m) { /* an overshoot out of the joint range (ADE_E_LIMITS): not counted */
            continue;
        }
        record(&st[1], ticks(t0, t1));
        for (m = 0; m < N_SAMPLES; ++m) {
            const ade_real t = traj.duration * (ade_real)m / (ade_real)(N_SAMPLES - 1);
                t0 = now(); fails += ade_traj_sample(&traj, t, q, qd, qdd) != ADE_OK; t1 = now();
            record(&st[2], ticks(t0, t1));
        }
    }
    printf("ICOUNT_OVERHEAD_TICKS %lu\n", (unsigned long)overhead);
    for (k = 0; k < 3; ++k) {
        printf("ICOUNT %s %d %.0f %.0f\n", st[k].name, st[k].n, (double)st[k].sum / (double)st[k].n / 0.8,
               (double)st[k].max / 0.8);
    }
    printf("ICOUNT_FAILS %d\n", fails);
    return fails != 0;
}
