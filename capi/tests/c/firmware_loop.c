/* The firmware loop of examples/firmware_loop.rs through the C ABI (ur5_pair): 1 kHz, hold the
 * object where it is at home and lift it 5 cm over the first second while squeezing it with
 * 10 N, the plant being the pair's own closed-chain forward dynamics integrated by Euler steps.
 * Prints every tick's status and torques, and every 100th step each arm's kernels and the plain
 * tick, as the bits of each double in hex; tests/c_firmware_loop.rs runs the same loop in Rust
 * and compares the text exactly. Build: cc -std=c11 -O2 -ffp-contract=off -I capi/include
 * firmware_loop.c libcoopdyn_capi.a -lm -lpthread -ldl */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "coopdyn_ur5_pair.h"

#define NJ COOPDYN_UR5_PAIR_JOINTS
#define NU COOPDYN_UR5_PAIR_NU
#define NE COOPDYN_UR5_PAIR_EPS
#define NT COOPDYN_UR5_PAIR_TASK_DIM
#define N1 COOPDYN_UR5_PAIR_ARM1_DOF
#define N2 COOPDYN_UR5_PAIR_ARM2_DOF

/* std::f64::consts::PI */
static const double PI = 3.14159265358979323846;
static const double DT = 1e-3;

static void bits(const double *v, int n) {
    for (int i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        printf(" %016llx", (unsigned long long)b);
    }
}

static void line(const char *what, int step, coopdyn_status st, const double *v, int n) {
    printf("%s %d %llx", what, step, (unsigned long long)st);
    bits(v, n);
    printf("\n");
}

/* Every kernel of one arm at (q, qd, qdd); n joints. */
#define ARM_KERNELS(arm, n, step, q, qd, qdd)                                             \
    do {                                                                                  \
        double p[3], rot[9], j[6 * (n)], a[6], d[(n) * (n)], c[n], t[n];                  \
        double kp[3], krot[9], kj[6 * (n)], ka[6];                                        \
        coopdyn_status s = coopdyn_ur5_pair_##arm##_tip_pose(q, p, rot);                  \
        line(#arm " p", step, s, p, 3);                                                   \
        line(#arm " rot", step, s, rot, 9);                                               \
        s = coopdyn_ur5_pair_##arm##_jacobian(q, j);                                      \
        line(#arm " jacobian", step, s, j, 6 * (n));                                      \
        s = coopdyn_ur5_pair_##arm##_jacobian_dot_qd(q, qd, a);                           \
        line(#arm " jacobian_dot_qd", step, s, a, 6);                                     \
        s = coopdyn_ur5_pair_##arm##_tip_kinematics(q, qd, kp, krot, kj, ka);             \
        line(#arm " tk p", step, s, kp, 3);                                               \
        line(#arm " tk rot", step, s, krot, 9);                                           \
        line(#arm " tk jacobian", step, s, kj, 6 * (n));                                  \
        line(#arm " tk jacobian_dot_qd", step, s, ka, 6);                                 \
        s = coopdyn_ur5_pair_##arm##_mass_matrix(q, d);                                   \
        line(#arm " mass_matrix", step, s, d, (n) * (n));                                 \
        s = coopdyn_ur5_pair_##arm##_bias(q, qd, c);                                      \
        line(#arm " bias", step, s, c, n);                                                \
        s = coopdyn_ur5_pair_##arm##_inverse_dynamics(q, qd, qdd, t);                    \
        line(#arm " inverse_dynamics", step, s, t, n);                                    \
    } while (0)

int main(void) {
    if (coopdyn_ur5_pair_input_hash() != COOPDYN_UR5_PAIR_INPUT_HASH) {
        fprintf(stderr, "the library's ur5_pair kernels (input hash %016llx) are not the header's\n",
                (unsigned long long)coopdyn_ur5_pair_input_hash());
        return 2;
    }
    printf("version %s\n", coopdyn_version());
    printf("sizes %zu %zu %zu %zu\n", sizeof(coopdyn_config), sizeof(coopdyn_ur5_pair_reference),
           sizeof(coopdyn_ur5_pair_gains), sizeof(coopdyn_ur5_pair_tracking_state));

    const coopdyn_config cfg = coopdyn_config_default();
    coopdyn_ur5_pair_gains gains;
    for (int i = 0; i < NT; i++) {
        gains.kp[i] = 100.0;
        gains.kd[i] = 20.0;
        gains.ki_eps[i] = 0.0;
    }
    gains.k_null = 0.0;
    gains.eps_integral_limit = 0.0;
    coopdyn_ur5_pair_tracking_state tracking;
    coopdyn_status st = coopdyn_ur5_pair_tracking_state_init(&tracking);
    if (st != COOPDYN_STATUS_OK) {
        return 3;
    }

    double q[NJ], qd[NJ] = {0}, tau[NJ] = {0}, qdd[NJ] = {0}, eps[NE];
    st = coopdyn_ur5_pair_home(q);
    if (st != COOPDYN_STATUS_OK) {
        fprintf(stderr, "the pair has no home\n");
        return 3;
    }
    /* Hold the object where it is at home, squeezing it with 10 N along the grasp line. */
    double p0[3], rot0[9], twist0[NT];
    st = coopdyn_ur5_pair_object(q, qd, &cfg, p0, rot0, twist0);
    line("object", 0, st, p0, 3);
    coopdyn_ur5_pair_reference reference;
    memset(&reference, 0, sizeof reference);
    for (int r = 0; r < 3; r++) {
        reference.p[r] = p0[r];
        for (int c = 0; c < 3; c++) {
            reference.rot[r][c] = rot0[3 * r + c];
        }
    }
    const double eps_desired[NE] = {10.0, 0.0, 0.0, 0.0, 0.0, 0.0};

    for (int step = 0; step < 2000; step++) {
        /* Lift the object by 5 cm over the first second (smooth cosine profile). */
        const double t = (double)step * DT;
        const double s = cos(fmin(t, 1.0) * PI);
        reference.p[2] = p0[2] + 0.025 * (1.0 - s);
        reference.twist[2] = t < 1.0 ? 0.025 * PI * sin(t * PI) : 0.0;
        reference.accel[2] = t < 1.0 ? 0.025 * (PI * PI) * cos(t * PI) : 0.0;
        st = coopdyn_ur5_pair_track_tick(q, qd, &reference, eps_desired, NULL, &gains, DT, &tracking,
                                         &cfg, tau);
        line("tick", step, st, tau, NJ);
        if (COOPDYN_STATUS_IS_FATAL(st)) {
            char text[1200];
            coopdyn_status_string(st, text, sizeof text);
            printf("fatal %d %s\n", step, text);
            return 0;
        }
        /* The plant (in firmware, send tau to the drives instead). */
        st = coopdyn_ur5_pair_forward_dynamics(q, qd, tau, &cfg, qdd, eps);
        if (COOPDYN_STATUS_IS_FATAL(st)) {
            printf("plant %d %llx\n", step, (unsigned long long)st);
            return 0;
        }
        if (step % 100 == 0) {
            line("qdd", step, st, qdd, NJ);
            line("eps", step, st, eps, NE);
            ARM_KERNELS(arm1, N1, step, q, qd, qdd);
            ARM_KERNELS(arm2, N2, step, q + N1, qd + N1, qdd + N1);
            double tau_p[NU], tau_f[NE], t2[NJ] = {0};
            for (int i = 0; i < NU; i++) {
                tau_p[i] = 0.01 * (double)(i + 1);
            }
            for (int i = 0; i < NE; i++) {
                tau_f[i] = eps_desired[i];
            }
            line("plain_tick", step, coopdyn_ur5_pair_tick(q, qd, tau_p, tau_f, &cfg, t2), t2, NJ);
        }
        for (int i = 0; i < NJ; i++) {
            qd[i] += DT * qdd[i];
            q[i] += DT * qd[i];
        }
    }
    double pe[3], re[9], te[NT];
    st = coopdyn_ur5_pair_object(q, qd, &cfg, pe, re, te);
    line("object", 2000, st, pe, 3);

    /* Unusable arguments: reported, never dereferenced; the tick still writes the safe torque. */
    double t3[NJ];
    for (int i = 0; i < NJ; i++) {
        t3[i] = 3.0;
    }
    st = coopdyn_ur5_pair_track_tick(NULL, qd, &reference, eps_desired, NULL, &gains, DT, &tracking,
                                     &cfg, t3);
    line("null_q", 0, st, t3, NJ);
    st = coopdyn_ur5_pair_arm1_mass_matrix(q, NULL);
    printf("null_out %llx\n", (unsigned long long)st);
    coopdyn_config bad = cfg;
    bad.safe_output = 7;
    st = coopdyn_ur5_pair_tick(q, qd, eps_desired, eps_desired, &bad, t3);
    line("bad_cfg", 0, st, t3, NJ);
    char text[1200];
    size_t n = coopdyn_status_string(st, text, sizeof text);
    printf("status_string %zu %s\n", n, text);
    char small[8];
    n = coopdyn_status_string(st, small, sizeof small);
    printf("status_string_cut %zu %s\n", n, small);
    printf("status_string_len %zu\n", coopdyn_status_string(COOPDYN_STATUS_OK, NULL, 0));
    return 0;
}
