/* Compiled scalar reference for benchmarks/throughput.py: the hardware's limit for one
 * trajectory at a time on one core.
 *
 * The same planar model as benchmarks/_scipy_model.py and debrisjax.PlanarModel (no wind,
 * constant gravity, USSA76 density below 86 km, full-circle aerodynamics, docs/model.md
 * section 2), integrated from release to ground impact by Dormand-Prince 5(4) with
 * diffrax's default step-size control: an I controller (factor = 0.9 err^(-1/5), clipped to
 * [0.2, 10], at most 0.9 after a rejected step), the RMS norm of error / (atol + rtol
 * max(|y0|, |y1|)), and diffrax's (Hairer's) initial step. The ground crossing is located on
 * Hairer's 4th-order dense output of the step (contd5) by bisection to 1e-12 s.
 *
 * Build and run (benchmarks/throughput.py does both):
 *     gcc -O2 -o planar_dopri5 planar_dopri5.c -lm
 *     ./planar_dopri5 SAMPLES OUT mass length area inertia cd0 cl_alpha cw cm_alpha cmq \
 *         speed altitude rtol atol
 * SAMPLES: one "gamma alpha pitch_rate" line per trajectory [rad, rad, rad/s]. OUT: one
 * "impact_time impact_x steps" line per trajectory (steps: accepted + rejected, as diffrax
 * counts them; NaN time and range if the fall did not end within 3600 s or 10^6 steps).
 * Prints the integration time [s] (reading and writing excluded) on stdout.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define G0 9.80665
#define R0 6356766.0
#define RSTAR 8.31432
#define M0 0.0289644
#define NLAYER 7

static const double H_BASE[NLAYER] = {0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3};
static const double LAPSE[NLAYER] = {-6.5e-3, 0.0, 1e-3, 2.8e-3, 0.0, -2.8e-3, -2e-3};
static double T_BASE[NLAYER], P_BASE[NLAYER];

typedef struct {
    double mass, length, area, inertia, cd0, cl_alpha, cw, cm_alpha, cmq;
} Body;

static void chain(void) {
    T_BASE[0] = 288.15;
    P_BASE[0] = 101325.0;
    for (int i = 0; i + 1 < NLAYER; i++) {
        double dh = H_BASE[i + 1] - H_BASE[i];
        T_BASE[i + 1] = T_BASE[i] + LAPSE[i] * dh;
        if (LAPSE[i] == 0.0)
            P_BASE[i + 1] = P_BASE[i] * exp(-G0 * M0 * dh / (RSTAR * T_BASE[i]));
        else
            P_BASE[i + 1] =
                P_BASE[i] * pow(T_BASE[i] / T_BASE[i + 1], G0 * M0 / (RSTAR * LAPSE[i]));
    }
}

static double density(double z) {
    if (z < 0.0) z = 0.0;
    double h = R0 * z / (R0 + z);
    int i = 0;
    while (i + 1 < NLAYER && h >= H_BASE[i + 1]) i++;
    double t = T_BASE[i] + LAPSE[i] * (h - H_BASE[i]);
    double p;
    if (LAPSE[i] == 0.0)
        p = P_BASE[i] * exp(-G0 * M0 * (h - H_BASE[i]) / (RSTAR * T_BASE[i]));
    else
        p = P_BASE[i] * pow(T_BASE[i] / t, G0 * M0 / (RSTAR * LAPSE[i]));
    return p * M0 / (RSTAR * t);
}

/* y = (x, z, u, w, theta, q) */
static void field(const Body *b, const double *y, double *f) {
    double u = y[2], w = y[3], theta = y[4], q = y[5];
    double v = hypot(u, w);
    double st = sin(theta), ct = cos(theta);
    double alpha = atan2(u * st - w * ct, u * ct + w * st);
    double s = sin(alpha), c = cos(alpha);
    double c_l = b->cl_alpha * s * c;
    double c_d = b->cd0 + b->cl_alpha * s * s + b->cw * s * s * fabs(s);
    double c_m = b->cm_alpha * s;
    double half = 0.5 * density(y[1]) * b->area * v;
    f[0] = u;
    f[1] = w;
    f[2] = half * (-c_d * u - c_l * w) / b->mass;
    f[3] = half * (-c_d * w + c_l * u) / b->mass - G0;
    f[4] = q;
    f[5] = half * b->length * (v * c_m + b->cmq * q * b->length / 2.0) / b->inertia;
}

/* Dormand-Prince 5(4) tableau with the embedded 4th-order weights diffrax's Dopri5 uses
 * (diffrax/_solver/dopri5.py), and Hairer's dense-output coefficients (dopri5.f, contd5). */
static const double A21 = 1.0 / 5, A31 = 3.0 / 40, A32 = 9.0 / 40, A41 = 44.0 / 45,
                    A42 = -56.0 / 15, A43 = 32.0 / 9, A51 = 19372.0 / 6561,
                    A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729,
                    A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247,
                    A64 = 49.0 / 176, A65 = -5103.0 / 18656, B1 = 35.0 / 384,
                    B3 = 500.0 / 1113, B4 = 125.0 / 192, B5 = -2187.0 / 6784, B6 = 11.0 / 84,
                    E1 = 35.0 / 384 - 1951.0 / 21600, E3 = 500.0 / 1113 - 22642.0 / 50085,
                    E4 = 125.0 / 192 - 451.0 / 720, E5 = -2187.0 / 6784 + 12231.0 / 42400,
                    E6 = 11.0 / 84 - 649.0 / 6300, E7 = -1.0 / 60,
                    D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

#define N 6

static double rms(const double *v) {
    double s = 0.0;
    for (int i = 0; i < N; i++) s += v[i] * v[i];
    return sqrt(s / N);
}

/* Hairer's initial step, as diffrax's PIDController (error order 5). */
static double initial_step(const Body *b, const double *y0, const double *f0, double rtol,
                           double atol) {
    double scale[N], tmp[N], y1[N], f1[N];
    for (int i = 0; i < N; i++) scale[i] = atol + fabs(y0[i]) * rtol;
    for (int i = 0; i < N; i++) tmp[i] = y0[i] / scale[i];
    double d0 = rms(tmp);
    for (int i = 0; i < N; i++) tmp[i] = f0[i] / scale[i];
    double d1 = rms(tmp);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    for (int i = 0; i < N; i++) y1[i] = y0[i] + h0 * f0[i];
    field(b, y1, f1);
    for (int i = 0; i < N; i++) tmp[i] = (f1[i] - f0[i]) / scale[i];
    double d2 = rms(tmp) / h0;
    double max_d = d1 > d2 ? d1 : d2;
    double h1 = max_d <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / max_d, 1.0 / 5.0);
    return fmin(100.0 * h0, h1);
}

/* One fall; returns the number of steps, writes impact time and range (NaN if none). */
static long fall(const Body *b, double *y, double rtol, double atol, double *t_hit,
                 double *x_hit) {
    double k1[N], k2[N], k3[N], k4[N], k5[N], k6[N], k7[N], yt[N], y1[N], err[N], r[5][N];
    double t = 0.0, t_max = 3600.0;
    field(b, y, k1);
    double h = initial_step(b, y, k1, rtol, atol);
    long steps = 0;
    *t_hit = NAN;
    *x_hit = NAN;
    while (t < t_max && steps < 1000000) {
        if (t + h > t_max) h = t_max - t;
        for (int i = 0; i < N; i++) yt[i] = y[i] + h * A21 * k1[i];
        field(b, yt, k2);
        for (int i = 0; i < N; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        field(b, yt, k3);
        for (int i = 0; i < N; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        field(b, yt, k4);
        for (int i = 0; i < N; i++)
            yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        field(b, yt, k5);
        for (int i = 0; i < N; i++)
            yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] +
                                A65 * k5[i]);
        field(b, yt, k6);
        for (int i = 0; i < N; i++)
            y1[i] = y[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
        field(b, y1, k7);
        for (int i = 0; i < N; i++) {
            double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] +
                            E7 * k7[i]);
            double scale = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
            err[i] = e / scale;
        }
        double scaled = rms(err);
        steps++;
        int keep = scaled < 1.0;
        double factor = 0.9 * pow(1.0 / scaled, 1.0 / 5.0);
        double fmin_ = keep ? 1.0 : 0.2, fmax_ = keep ? 10.0 : 0.9;
        factor = factor < fmin_ ? fmin_ : (factor > fmax_ ? fmax_ : factor);
        if (!isfinite(factor)) factor = keep ? 10.0 : 0.2;
        if (keep) {
            if (y1[1] <= 0.0) { /* ground crossed in [t, t + h]: locate it on the dense output */
                for (int i = 0; i < N; i++) {
                    r[0][i] = y[i];
                    r[1][i] = y1[i] - y[i];
                    r[2][i] = h * k1[i] - r[1][i];
                    r[3][i] = r[1][i] - h * k7[i] - r[2][i];
                    r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] +
                                   D6 * k6[i] + D7 * k7[i]);
                }
                double lo = 0.0, hi = 1.0;
                while ((hi - lo) * h > 1e-12) {
                    double s = 0.5 * (lo + hi), s1 = 1.0 - s;
                    double z = r[0][1] +
                               s * (r[1][1] + s1 * (r[2][1] + s * (r[3][1] + s1 * r[4][1])));
                    if (z > 0.0) lo = s; else hi = s;
                }
                double s = 0.5 * (lo + hi), s1 = 1.0 - s;
                *t_hit = t + s * h;
                *x_hit = r[0][0] + s * (r[1][0] + s1 * (r[2][0] + s * (r[3][0] + s1 * r[4][0])));
                return steps;
            }
            t += h;
            for (int i = 0; i < N; i++) {
                y[i] = y1[i];
                k1[i] = k7[i];
            }
        }
        h *= factor;
    }
    return steps;
}

int main(int argc, char **argv) {
    if (argc != 16) {
        fprintf(stderr, "usage: %s SAMPLES OUT mass length area inertia cd0 cl_alpha cw "
                        "cm_alpha cmq speed altitude rtol atol\n", argv[0]);
        return 2;
    }
    Body b = {atof(argv[3]), atof(argv[4]), atof(argv[5]), atof(argv[6]), atof(argv[7]),
              atof(argv[8]), atof(argv[9]), atof(argv[10]), atof(argv[11])};
    double speed = atof(argv[12]), altitude = atof(argv[13]);
    double rtol = atof(argv[14]), atol = atof(argv[15]);
    chain();
    FILE *in = fopen(argv[1], "r");
    if (!in) { perror(argv[1]); return 2; }
    long cap = 1024, n = 0;
    double *samples = malloc(3 * cap * sizeof(double));
    while (fscanf(in, "%lf %lf %lf", &samples[3 * n], &samples[3 * n + 1],
                  &samples[3 * n + 2]) == 3) {
        if (++n == cap) samples = realloc(samples, 3 * (cap *= 2) * sizeof(double));
    }
    fclose(in);
    double *out = malloc(3 * (n ? n : 1) * sizeof(double));
    struct timespec start, stop;
    clock_gettime(CLOCK_MONOTONIC, &start);
    for (long k = 0; k < n; k++) {
        double g = samples[3 * k], a = samples[3 * k + 1], q = samples[3 * k + 2];
        double y[N] = {0.0, altitude, speed * cos(g), speed * sin(g), g + a, q};
        double t_hit, x_hit;
        long steps = fall(&b, y, rtol, atol, &t_hit, &x_hit);
        out[3 * k] = t_hit;
        out[3 * k + 1] = x_hit;
        out[3 * k + 2] = (double)steps;
    }
    clock_gettime(CLOCK_MONOTONIC, &stop);
    FILE *o = fopen(argv[2], "w");
    if (!o) { perror(argv[2]); return 2; }
    for (long k = 0; k < n; k++) fprintf(o, "%.17g %.17g %.0f\n", out[3 * k], out[3 * k + 1],
                                         out[3 * k + 2]);
    fclose(o);
    printf("%.9f\n", (stop.tv_sec - start.tv_sec) + 1e-9 * (stop.tv_nsec - start.tv_nsec));
    return 0;
}
