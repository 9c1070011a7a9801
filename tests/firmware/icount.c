/* Instructions per call of every public function on the emulated Cortex-M4F (QEMU mps2-an386).
 *
 * QEMU runs with `-icount shift=5`: every guest instruction advances the virtual clock by 2^5 ns, and
 * SysTick on mps2-an386 counts the 25 MHz system clock, so it ticks 0.8 times per instruction.
 * A call's count is (SysTick ticks around it, less the ticks of an empty measurement) / 0.8. These are
 * instruction counts, a lower bound on cycles (QEMU models no pipeline, wait states or FPU latency).
 *
 * Inputs: joint vectors drawn uniformly within the left arm's limits by a fixed LCG, the same in
 * every build; IK targets are the tool origins of such q_true, with a random in-limit seed ("random")
 * or q_true + 0.01 rad on every joint, clamped ("tracking"). Prints one line per function:
 *   ICOUNT <name> <calls> <mean instructions> <max instructions>
 */
#include <stdint.h>
#include <stdio.h>

#include "ade_arm.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_MASK 0xFFFFFFu
#define N_CALLS 200

static const double lo[4] = {-1.5707963267948966, -1.5707963267948966, -1.5707963267948966, -0.7504915783575616};
static const double hi[4] = {1.5707963267948966, 3.141592653589793, 1.5707963267948966, 1.3962634015954636};

static uint32_t rng_state = 12345u;

static double uniform(double a, double b)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return a + (b - a) * (double)(rng_state >> 8) / 16777216.0;
}

static void random_q(ade_real q[4])
{
    int i;
    for (i = 0; i < 4; ++i) {
        q[i] = (ade_real)uniform(lo[i], hi[i]);
    }
}

static uint32_t now(void)
{
    return SYST_CVR;
}

static uint32_t ticks(uint32_t t0, uint32_t t1)
{
    return (t0 - t1) & SYST_MASK; /* down counter */
}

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

static void report(const stat *s)
{
    /* instructions = ticks / 0.8 */
    const double mean = (double)s->sum / (double)s->n / 0.8;
    printf("ICOUNT %s %d %.0f %.0f\n", s->name, s->n, mean, (double)s->max / 0.8);
}

int main(void)
{
    stat st[9] = {{"ade_fk", 0, 0, 0}, {"ade_where", 0, 0, 0}, {"ade_jacobian", 0, 0, 0},
                  {"ade_jacobian_tool", 0, 0, 0}, {"ade_gravity", 0, 0, 0}, {"ade_point", 0, 0, 0},
                  {"ade_check_limits", 0, 0, 0}, {"ade_ik_random", 0, 0, 0}, {"ade_ik_tracking", 0, 0, 0}};
    ade_real q[4], seed[4], out[24], T[16], target[3], err;
    uint32_t t0, t1, best = SYST_MASK;
    int k, i, fails = 0;
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    for (k = 0; k < 16; ++k) { /* the cost of the measurement itself */
        t0 = now();
        t1 = now();
        best = ticks(t0, t1) < best ? ticks(t0, t1) : best;
    }
    overhead = best;
    for (k = 0; k < N_CALLS; ++k) {
        random_q(q);
        t0 = now(); fails += ade_fk(ADE_LEFT, q, T) != ADE_OK; t1 = now(); record(&st[0], ticks(t0, t1));
        t0 = now(); fails += ade_where(ADE_LEFT, q, T) != ADE_OK; t1 = now(); record(&st[1], ticks(t0, t1));
        t0 = now(); fails += ade_jacobian(ADE_LEFT, q, out) != ADE_OK; t1 = now(); record(&st[2], ticks(t0, t1));
        t0 = now(); fails += ade_jacobian_tool(ADE_LEFT, q, out) != ADE_OK; t1 = now(); record(&st[3], ticks(t0, t1));
        t0 = now(); fails += ade_gravity(ADE_LEFT, q, (ade_real)0.2, out) != ADE_OK; t1 = now(); record(&st[4], ticks(t0, t1));
        for (i = 0; i < 3; ++i) {
            target[i] = T[4 * i + 3];
        }
        t0 = now(); (void)ade_point(ADE_LEFT, target, 1, out); t1 = now(); record(&st[5], ticks(t0, t1));
        t0 = now(); fails += ade_check_limits(ADE_LEFT, q) != ADE_OK; t1 = now(); record(&st[6], ticks(t0, t1));
        random_q(seed);
        t0 = now(); fails += ade_ik(ADE_LEFT, target, seed, out, &err) != ADE_OK; t1 = now(); record(&st[7], ticks(t0, t1));
        for (i = 0; i < 4; ++i) {
            const ade_real s = q[i] + (ade_real)0.01;
            seed[i] = s > (ade_real)hi[i] ? (ade_real)hi[i] : s;
        }
        t0 = now(); fails += ade_ik(ADE_LEFT, target, seed, out, &err) != ADE_OK; t1 = now(); record(&st[8], ticks(t0, t1));
    }
    printf("ICOUNT_OVERHEAD_TICKS %lu\n", (unsigned long)overhead);
    for (k = 0; k < 9; ++k) {
        report(&st[k]);
    }
    printf("ICOUNT_FAILS %d\n", fails);
    return fails != 0;
}
