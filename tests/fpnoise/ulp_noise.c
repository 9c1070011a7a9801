/* ulp_noise.so: another machine's libm, simulated on this one (LD_PRELOAD).
 *
 * Two machines with the same package versions still differ in the last ulp of transcendental
 * functions: glibc picks FMA or non-FMA variants by CPU, NumPy dispatches sin/cos/exp to SIMD
 * kernels (AVX-512 SVML) where the CPU has them. This shim wraps libm's double functions and moves
 * each result by one ulp up or down, or leaves it, by a hash of the argument bits and of
 * ADE_ULP_NOISE_SEED: deterministic for a seed, and a different "machine" for each seed.
 * Results that every libm returns exactly (0, +-1, non-finite, f(0)) are left alone.
 * Build: cc -O2 -fno-builtin -shared -fPIC ulp_noise.c -o ulp_noise.so -ldl
 * (-fno-builtin: the compiler must not turn sin(x) and cos(x) of one x into a call to our sincos).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t noise_seed(void)
{
    static uint64_t seed;
    static int ready;
    if (!ready) {
        const char *text = getenv("ADE_ULP_NOISE_SEED");
        seed = text ? strtoull(text, NULL, 10) : 1u;
        ready = 1;
    }
    return seed;
}

/* splitmix64 finaliser of the argument bits and the seed: which way a result moves */
static uint64_t mix(uint64_t x)
{
    x ^= noise_seed() * 0x9E3779B97F4A7C15ull;
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static uint64_t bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double nudge(double y, uint64_t h)
{
    if (!isfinite(y) || y == 0.0 || y == 1.0 || y == -1.0) {
        return y;
    }
    switch (h & 3u) {
    case 1: return nextafter(y, INFINITY);
    case 2: return nextafter(y, -INFINITY);
    default: return y;
    }
}

#define REAL(type, name) \
    static type real_fn; \
    if (!real_fn) { real_fn = (type)dlsym(RTLD_NEXT, name); }

typedef double (*fn1)(double);
typedef double (*fn2)(double, double);

#define WRAP1(name, salt) \
    double name(double x) \
    { \
        REAL(fn1, #name) \
        const double y = real_fn(x); \
        return x == 0.0 ? y : nudge(y, mix(bits(x) ^ (salt))); \
    }
#define WRAP2(name, salt) \
    double name(double a, double b) \
    { \
        REAL(fn2, #name) \
        return nudge(real_fn(a, b), mix(bits(a) * 31u ^ bits(b) ^ (salt))); \
    }

WRAP1(sin, 1) WRAP1(cos, 2) WRAP1(tan, 3) WRAP1(exp, 4) WRAP1(log, 5) WRAP1(atan, 6) WRAP1(asin, 7)
WRAP1(acos, 8) WRAP1(sinh, 9) WRAP1(cosh, 10) WRAP1(tanh, 11) WRAP1(expm1, 12) WRAP1(log1p, 13)
WRAP1(log10, 14) WRAP1(log2, 15) WRAP1(exp2, 16) WRAP1(cbrt, 17)
WRAP2(atan2, 18) WRAP2(pow, 19) WRAP2(hypot, 20)

typedef void (*fn_sincos)(double, double *, double *);

void sincos(double x, double *s, double *c)
{
    REAL(fn_sincos, "sincos")
    real_fn(x, s, c);
    if (x != 0.0) {
        *s = nudge(*s, mix(bits(x) ^ 21u));
        *c = nudge(*c, mix(bits(x) ^ 22u));
    }
}
