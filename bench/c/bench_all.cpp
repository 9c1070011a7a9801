// One-process benchmark of the generated C library against its peers (bench/bench_c.py builds and runs
// it; not a test). Three builds of ade_arm.c live side by side, every public symbol renamed by -D
// macros (ade_variants.h, written by bench_c.py): td = the library before the IK search redesign (commit 94de798, double),
// nd = this checkout in double, nf = this checkout in float (ADE_SINGLE_PRECISION). Peers: Pinocchio
// and Orocos KDL (peers.h), the hand-written 4x4 DH chain and the damped-least-squares IK with restarts
// (dh_chain.c, ik_dls.c, on the nd build). Kernel rows: old = generated/c at a60ee95 (ade_arm.c and
// ade_dynamics.c, symbols prefixed old_ by objcopy; BENCH_HAVE_OLD), ade_inverse_dynamics of nd/nf
// against Pinocchio's rnea on the URDF (pin_init_urdf). Inputs come from the data file bench_c.py writes (left arm):
//   bench_all DATA URDF check            -> max |difference| of every case's output against nd
//   bench_all DATA URDF solve OUT        -> every IK case's q_out over its set (judged in Python)
//   bench_all DATA URDF time ROUNDS      -> "ns CASE ROUND ns_per_call": interleaved rounds, every case
//                                           over the same inputs in each round, the order rotated
//   bench_all DATA URDF count K_KERNEL K_IK -> under callgrind: per case, the counters zeroed, K calls,
//                                           dumped as "CASE"; then zeroed and dumped with no call as
//                                           "CASE#0" (the client requests' own cost, subtracted)
#include <valgrind/callgrind.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ade_variants.h"
#include "peers.h"

extern "C" {
#include "dh_chain.h"
int ik_dls(int arm, const double target[3], const double seed[4], const double lo[4], const double hi[4],
           int restarts, unsigned *rng, double q[4], double *err, int *iters);
}

namespace {

volatile double sink;

// ---- the data file: records (name: 48 bytes, rows, cols: int32, rows*cols doubles) ----
struct Mat {
    int rows = 0, cols = 0;
    std::vector<double> v;
    const double *row(int i) const { return v.data() + (size_t)i * (size_t)cols; }
};

std::map<std::string, Mat> read_data(const char *path) {
    std::map<std::string, Mat> out;
    FILE *f = std::fopen(path, "rb");
    if (!f) {
        std::perror(path);
        std::exit(2);
    }
    char name[48];
    int dims[2];
    while (std::fread(name, 1, sizeof name, f) == sizeof name && std::fread(dims, sizeof(int), 2, f) == 2) {
        Mat m;
        m.rows = dims[0];
        m.cols = dims[1];
        m.v.resize((size_t)m.rows * (size_t)m.cols);
        if (std::fread(m.v.data(), sizeof(double), m.v.size(), f) != m.v.size()) break;
        out[std::string(name, strnlen(name, sizeof name))] = m;
    }
    std::fclose(f);
    return out;
}

const Mat &need(const std::map<std::string, Mat> &d, const std::string &k) {
    auto it = d.find(k);
    if (it == d.end()) {
        std::fprintf(stderr, "bench_all: no %s in the data file\n", k.c_str());
        std::exit(2);
    }
    return it->second;
}

// ---- cases ----
// `one(i)` computes input i and returns its output vector (for check/solve); `loop(count)` calls the
// case `count` times cycling over its inputs, with the call inlined into the loop.
struct Case {
    std::string name, group;
    int n;
    int out_len;
    std::function<void(int, double *)> one;
    std::function<void(long)> loop;
};

template <class F>
Case make_case(const std::string &name, const std::string &group, int n, int out_len, F f) {
    Case c;
    c.name = name;
    c.group = group;
    c.n = n;
    c.out_len = out_len;
    c.one = [f](int i, double *out) { f(i, out); };
    c.loop = [f, n](long count) {
        double out[24];
        int i = 0;
        for (long k = 0; k < count; ++k) {
            f(i, out);
            sink = out[0];
            if (++i == n) i = 0;
        }
    };
    return c;
}

template <class T>
std::vector<T> convert(const Mat &m) {
    return std::vector<T>(m.v.begin(), m.v.end());
}

struct Inputs {  // one set of inputs, in both precisions (float converted once, outside the loops)
    int n;
    std::vector<double> a, b;  // kernels: a = q; IK: a = targets (n x 3), b = seeds (n x 4)
    std::vector<float> af, bf;
};

std::vector<Case> build_cases(const std::map<std::string, Mat> &d, std::vector<Inputs> &store) {
    const Mat &lo = need(d, "lo"), &hi = need(d, "hi"), &dh = need(d, "dh");
    static dh_row rows[4];
    for (int i = 0; i < 4; ++i) rows[i] = dh_row{dh.row(i)[0], dh.row(i)[1], dh.row(i)[2], dh.row(i)[3]};
    static double LO[4], HI[4];
    for (int j = 0; j < 4; ++j) {
        LO[j] = lo.v[j];
        HI[j] = hi.v[j];
    }
    store.reserve(64);  // stable addresses: the cases keep pointers into it
    std::vector<Case> cs;
    {
        const Mat &q = need(d, "kernel/q");
        store.push_back(Inputs{q.rows, q.v, {}, convert<float>(q), {}});
        const Inputs &in = store.back();
        const int n = in.n;
        const double *Q = in.a.data();
        const float *Qf = in.af.data();
        // where: the tool frame (4x4) in the base; peers give the tool origin
        cs.push_back(make_case("where/today", "where", n, 3, [Q](int i, double *o) {
            double T[16]; td::td_ade_where(td::ADE_LEFT, Q + 4 * i, T); o[0] = T[3]; o[1] = T[7]; o[2] = T[11]; }));
        cs.push_back(make_case("where/new_double", "where", n, 3, [Q](int i, double *o) {
            double T[16]; nd::nd_ade_where(nd::ADE_LEFT, Q + 4 * i, T); o[0] = T[3]; o[1] = T[7]; o[2] = T[11]; }));
        cs.push_back(make_case("where/new_float", "where", n, 3, [Qf](int i, double *o) {
            float T[16]; nf::nf_ade_where(nf::ADE_LEFT, Qf + 4 * i, T); o[0] = (double)T[3]; o[1] = (double)T[7]; o[2] = (double)T[11]; }));
        cs.push_back(make_case("where/pinocchio", "where", n, 3, [Q](int i, double *o) { pin_where(Q + 4 * i, o); }));
        cs.push_back(make_case("where/kdl", "where", n, 3, [Q](int i, double *o) { kdl_where(Q + 4 * i, o); }));
        cs.push_back(make_case("fk/dh_chain", "fk", n, 3, [Q](int i, double *o) {  // frame 4, not the tool
            double T[16]; dh_chain_fk(rows, Q + 4 * i, T); o[0] = T[3]; o[1] = T[7]; o[2] = T[11]; }));
        cs.push_back(make_case("jacobian/today", "jacobian", n, 24, [Q](int i, double *o) { td::td_ade_jacobian(td::ADE_LEFT, Q + 4 * i, o); }));
        cs.push_back(make_case("jacobian/new_double", "jacobian", n, 24, [Q](int i, double *o) { nd::nd_ade_jacobian(nd::ADE_LEFT, Q + 4 * i, o); }));
        cs.push_back(make_case("jacobian/new_float", "jacobian", n, 24, [Qf](int i, double *o) {
            float J[24]; nf::nf_ade_jacobian(nf::ADE_LEFT, Qf + 4 * i, J); for (int k = 0; k < 24; ++k) o[k] = (double)J[k]; }));
        cs.push_back(make_case("jacobian/pinocchio", "jacobian", n, 24, [Q](int i, double *o) { pin_jacobian(Q + 4 * i, o); }));
        cs.push_back(make_case("jacobian/kdl", "jacobian", n, 24, [Q](int i, double *o) { kdl_jacobian(Q + 4 * i, o); }));
        // gravity: holding torques, no payload (the peers' models carry none)
        cs.push_back(make_case("gravity/today", "gravity", n, 4, [Q](int i, double *o) { td::td_ade_gravity(td::ADE_LEFT, Q + 4 * i, 0.0, o); }));
        cs.push_back(make_case("gravity/new_double", "gravity", n, 4, [Q](int i, double *o) { nd::nd_ade_gravity(nd::ADE_LEFT, Q + 4 * i, 0.0, o); }));
        cs.push_back(make_case("gravity/new_float", "gravity", n, 4, [Qf](int i, double *o) {
            float t[4]; nf::nf_ade_gravity(nf::ADE_LEFT, Qf + 4 * i, 0.0f, t); for (int k = 0; k < 4; ++k) o[k] = (double)t[k]; }));
        cs.push_back(make_case("gravity/pinocchio", "gravity", n, 4, [Q](int i, double *o) { pin_gravity(Q + 4 * i, o); }));
        cs.push_back(make_case("gravity/kdl", "gravity", n, 4, [Q](int i, double *o) { kdl_gravity(Q + 4 * i, o); }));
#ifdef BENCH_HAVE_OLD
        // the kernels before the 2026-12-20 kernel work (old = generated/c at a60ee95, symbols prefixed by objcopy)
        cs.push_back(make_case("where/old", "where", n, 3, [Q](int i, double *o) {
            double T[16]; old::old_ade_where(old::ADE_LEFT, Q + 4 * i, T); o[0] = T[3]; o[1] = T[7]; o[2] = T[11]; }));
        cs.push_back(make_case("jacobian/old", "jacobian", n, 24, [Q](int i, double *o) { old::old_ade_jacobian(old::ADE_LEFT, Q + 4 * i, o); }));
        cs.push_back(make_case("gravity/old", "gravity", n, 4, [Q](int i, double *o) { old::old_ade_gravity(old::ADE_LEFT, Q + 4 * i, 0.0, o); }));
#endif
    }
    {  // inverse dynamics: random in-limit q, qd, qdd (kernel/q and the rates bench_c.py writes), no payload
        const Mat &q = need(d, "kernel/q"), &qd = need(d, "kernel/qd"), &qdd = need(d, "kernel/qdd");
        store.push_back(Inputs{q.rows, q.v, qd.v, convert<float>(q), convert<float>(qd)});
        store.push_back(Inputs{qdd.rows, qdd.v, {}, convert<float>(qdd), {}});
        const Inputs &in = store[store.size() - 2], &acc = store.back();
        const int n = in.n;
        const double *Q = in.a.data(), *V = in.b.data(), *A = acc.a.data();
        const float *Qf = in.af.data(), *Vf = in.bf.data(), *Af = acc.af.data();
        cs.push_back(make_case("inverse_dynamics/new_double", "inverse_dynamics", n, 4, [Q, V, A](int i, double *o) {
            nd::nd_ade_inverse_dynamics(nd::ADE_LEFT, Q + 4 * i, V + 4 * i, A + 4 * i, 0.0, o); }));
        cs.push_back(make_case("inverse_dynamics/new_float", "inverse_dynamics", n, 4, [Qf, Vf, Af](int i, double *o) {
            float t[4]; nf::nf_ade_inverse_dynamics(nf::ADE_LEFT, Qf + 4 * i, Vf + 4 * i, Af + 4 * i, 0.0f, t);
            for (int k = 0; k < 4; ++k) o[k] = (double)t[k]; }));
        cs.push_back(make_case("inverse_dynamics/pinocchio", "inverse_dynamics", n, 4, [Q, V, A](int i, double *o) {
            pin_rnea(Q + 4 * i, V + 4 * i, A + 4 * i, o); }));
#ifdef BENCH_HAVE_OLD
        cs.push_back(make_case("inverse_dynamics/old", "inverse_dynamics", n, 4, [Q, V, A](int i, double *o) {
            old::old_ade_inverse_dynamics(old::ADE_LEFT, Q + 4 * i, V + 4 * i, A + 4 * i, 0.0, o); }));
#endif
    }
    const Mat &sets = need(d, "ik/sets");  // row i: set index (names below, as bench_c.py writes them)
    static const char *SET_NAMES[] = {"random", "tracking", "at1", "at2", "at3", "near", "elbow"};
    for (int s = 0; s < sets.rows; ++s) {
        const std::string set = SET_NAMES[(int)sets.v[(size_t)s]];
        const Mat &t = need(d, "ik/" + set + "/target"), &sd = need(d, "ik/" + set + "/seed");
        store.push_back(Inputs{t.rows, t.v, sd.v, convert<float>(t), convert<float>(sd)});
        const Inputs &in = store.back();
        const int n = in.n;
        const double *T = in.a.data(), *S = in.b.data();
        const float *Tf = in.af.data(), *Sf = in.bf.data();
        const std::string g = "ik_" + set;
        // out: q (4), status / starts / ok flag (1)
        cs.push_back(make_case(g + "/today", g, n, 5, [T, S](int i, double *o) {
            double e; o[4] = (double)td::td_ade_ik(td::ADE_LEFT, T + 3 * i, S + 4 * i, o, &e); }));
        cs.push_back(make_case(g + "/new_double", g, n, 5, [T, S](int i, double *o) {
            double e; o[4] = (double)nd::nd_ade_ik(nd::ADE_LEFT, T + 3 * i, S + 4 * i, o, &e); }));
        cs.push_back(make_case(g + "/new_float", g, n, 5, [Tf, Sf](int i, double *o) {
            float q[4] = {0, 0, 0, 0}, e; o[4] = (double)nf::nf_ade_ik(nf::ADE_LEFT, Tf + 3 * i, Sf + 4 * i, q, &e);
            for (int k = 0; k < 4; ++k) o[k] = (double)q[k]; }));
        cs.push_back(make_case(g + "/kdl_lma", g, n, 5, [T, S](int i, double *o) {
            unsigned rng = (unsigned)i * 2654435761u + 1u;
            o[4] = (double)kdl_ik(T + 3 * i, S + 4 * i, 20, 1e-9, &rng, o); }));
        cs.push_back(make_case(g + "/dls_1start", g, n, 5, [T, S](int i, double *o) {
            unsigned rng = (unsigned)i * 2654435761u + 1u; double e; int it;
            o[4] = (double)ik_dls(0, T + 3 * i, S + 4 * i, LO, HI, 0, &rng, o, &e, &it); }));
        cs.push_back(make_case(g + "/dls_20restarts", g, n, 5, [T, S](int i, double *o) {
            unsigned rng = (unsigned)i * 2654435761u + 1u; double e; int it;
            o[4] = (double)ik_dls(0, T + 3 * i, S + 4 * i, LO, HI, 20, &rng, o, &e, &it); }));
    }
    return cs;
}

double now_ns() {
    return (double)std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch()).count();
}

// check: every kernel case's output against nd's over all inputs (max |difference|)
void check(std::vector<Case> &cs) {
    std::map<std::string, const Case *> ref;
    for (const Case &c : cs)
        if (c.name.find("/new_double") != std::string::npos) ref[c.group] = &c;
    for (const Case &c : cs) {
        if (c.group.rfind("ik_", 0) == 0 || !ref.count(c.group)) continue;
        double worst = 0, a[24], b[24];
        for (int i = 0; i < c.n; ++i) {
            c.one(i, a);
            ref[c.group]->one(i, b);
            for (int k = 0; k < c.out_len; ++k) worst = std::max(worst, std::fabs(a[k] - b[k]));
        }
        std::printf("check %s %.3e\n", c.name.c_str(), worst);
    }
}

void solve(std::vector<Case> &cs, const char *path) {
    FILE *f = std::fopen(path, "wb");
    for (const Case &c : cs) {
        if (c.group.rfind("ik_", 0) != 0) continue;
        std::fprintf(stderr, "[bench_c] solving %s (%d targets)\n", c.name.c_str(), c.n);
        char name[48] = {0};
        std::strncpy(name, c.name.c_str(), sizeof name - 1);
        int dims[2] = {c.n, 5};
        std::fwrite(name, 1, sizeof name, f);
        std::fwrite(dims, sizeof(int), 2, f);
        for (int i = 0; i < c.n; ++i) {
            double o[5];
            c.one(i, o);
            std::fwrite(o, sizeof(double), 5, f);
        }
    }
    std::fclose(f);
}

void time_rounds(std::vector<Case> &cs, int rounds) {
    // calls per case and round: whole passes over its inputs, at least ~2 ms of work
    std::vector<long> calls(cs.size());
    const double t_start = now_ns();
    for (size_t k = 0; k < cs.size(); ++k) {
        const double t0 = now_ns();
        cs[k].loop(cs[k].n);
        const double per_pass = now_ns() - t0;
        const long passes = std::max(1L, (long)std::ceil(2e6 / std::max(per_pass, 1.0)));
        calls[k] = passes * cs[k].n;
    }
    std::fprintf(stderr, "[bench_c] warm-up and calibration: %.1f s\n", (now_ns() - t_start) * 1e-9);
    const size_t m = cs.size();
    for (int r = 0; r < rounds; ++r) {
        const double t_round = now_ns();
        for (size_t j = 0; j < m; ++j) {
            const size_t k = (j + (size_t)r * (m / (size_t)rounds + 1)) % m;  // the order rotated each round
            const double t0 = now_ns();
            cs[k].loop(calls[k]);
            std::printf("ns %s %d %.3f\n", cs[k].name.c_str(), r, (now_ns() - t0) / (double)calls[k]);
        }
        std::fflush(stdout);
        std::fprintf(stderr, "[bench_c] round %d/%d (%.1f s)\n", r + 1, rounds, (now_ns() - t_round) * 1e-9);
    }
}

void count(std::vector<Case> &cs, long k_kernel, long k_ik) {
    for (Case &c : cs) {
        const long k = c.group.rfind("ik_", 0) == 0 ? k_ik : k_kernel;
        std::fprintf(stderr, "[bench_c] callgrind: %s (%ld calls)\n", c.name.c_str(), k);
        c.loop(1);  // first call outside the count (lazy binding, cold caches of the data)
        // the labels outlive the requests (the macros keep the pointer past the full expression)
        const std::string label_k = c.name + " " + std::to_string(k), label_0 = c.name + " 0";
        CALLGRIND_ZERO_STATS;
        c.loop(k);
        CALLGRIND_DUMP_STATS_AT(label_k.c_str());
        CALLGRIND_ZERO_STATS;
        c.loop(0);
        CALLGRIND_DUMP_STATS_AT(label_0.c_str());
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: bench_all DATA URDF check | solve OUT | time ROUNDS | count K_KERNEL K_IK\n");
        return 2;
    }
    const auto d = read_data(argv[1]);
    const Mat &lo = need(d, "lo"), &hi = need(d, "hi"), &g = need(d, "g");
    pin_init(need(d, "pin/place").v.data(), need(d, "pin/tool").v.data(), need(d, "pin/mass").v.data(),
             need(d, "pin/com").v.data(), need(d, "pin/inertia").v.data(), g.v[0]);
    if (kdl_init(argv[2], "left_base", "left_tool", lo.v.data(), hi.v.data(), g.v[0]) != 0) return 1;
    pin_init_urdf(argv[2], "left_finger_upper_joint", "left_finger_lower_joint", g.v[0]);
    std::vector<Inputs> store;
    std::vector<Case> cs = build_cases(d, store);
    const std::string mode = argv[3];
    if (mode == "check") check(cs);
    else if (mode == "solve" && argc >= 5) solve(cs, argv[4]);
    else if (mode == "time" && argc >= 5) time_rounds(cs, std::atoi(argv[4]));
    else if (mode == "count" && argc >= 6) count(cs, std::atol(argv[4]), std::atol(argv[5]));
    else {
        std::fprintf(stderr, "bench_all: unknown mode %s\n", mode.c_str());
        return 2;
    }
    return 0;
}
