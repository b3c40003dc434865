/* Evaluate a fitted cohesive closure from C (C99, libm only).
 *
 * The closure is given by its two flat arrays, the layout of
 * cohesive.closures.layout (version 2), written from Python with
 *
 *     ia, fa = Closure.load("results/closures/paper_cases/jc_gbeta.json").kernel_arrays()
 *     with open("jc_gbeta.flat", "w") as fh:
 *         fh.write(" ".join(map(str, ia)) + "\n" + " ".join(map(repr, map(float, fa))) + "\n")
 *
 *   ia = [2, form, scale, n, code_1..code_n, p, t, q_11..q_tn, b, occ_11..occ_bb]
 *   fa = [param_1..param_p, lo_1..lo_n, hi_1..hi_n, mu_1..mu_n, s_1..s_n]
 *
 * b = 0: no support grid (the validity box alone); otherwise the row-major
 * occupancy (0/1) of a b x b grid over (ln x_1, ln x_2) spanning the box.
 *
 * Units: R* [m], m* [kg], E* [Pa], gamma [J/m^2] (per surface), A [s], v0 [m/s];
 * the result is the closure's target in SI units (docs/using-closures.md).
 * tests/test_closure_c.py compiles this file and compares it with Closure.predict.
 *
 * Build the stand-alone reader:  cc -O2 -DCLOSURE_MAIN closure.c -lm -o closure
 *   ./closure jc_gbeta.flat < points.txt   (one "R m E gamma A v0" per line)
 */
#include <math.h>

/* Hertz maximum overlap delta_H = (15 m v0^2 / (16 E sqrt(R)))^(2/5) [m] */
static double max_overlap(double R, double m, double E, double v0)
{
    return pow(15.0 * m * v0 * v0 / (16.0 * E * sqrt(R)), 0.4);
}

/* input number `code`, order of cohesive.closures.quantities.INPUTS */
static double input_value(long code, double R, double m, double E, double gamma, double A, double v0)
{
    const double pi = 3.14159265358979323846;
    switch (code) {
    case 0: return R / (v0 * A);                    /* Pi1 */
    case 1: return m / (gamma * A * A);             /* Pi2 */
    case 2: return E * v0 * A / gamma;              /* Pi3 */
    case 3: return R * E * A * A / m;               /* X */
    case 4: return v0 * A / R;                      /* Y */
    case 5: return sqrt(4.0 * pi * gamma / E) * pow(R, 0.25) * pow(max_overlap(R, m, E, v0), -0.75); /* g */
    case 6: return A * v0 / max_overlap(R, m, E, v0);                                                 /* beta */
    case 7: return 1.5 * A * pow(4.0 / 3.0 * E * sqrt(R) / m, 0.4) * pow(v0, 0.2);                   /* kappa */
    case 8: return R * E / gamma;                   /* Pi1Pi3 */
    default: return NAN;
    }
}

/* scale number `code`, order of cohesive.closures.quantities.SCALES */
static double scale_value(long code, double R, double m, double E, double gamma, double A, double v0)
{
    switch (code) {
    case 0: return 1.0;                                   /* none */
    case 1: return v0 * gamma * A * A;                    /* paper */
    case 2: return m * v0;                                /* momentum */
    case 3: return A;                                     /* A */
    case 4: return max_overlap(R, m, E, v0) / v0;         /* hertz_time */
    case 5: return R;                                     /* R */
    case 6: return sqrt(R * max_overlap(R, m, E, v0));    /* hertz_radius */
    case 7: return R / A;                                 /* R_over_A */
    default: return NAN;
    }
}

/* the closure's target [SI] at one point; no range check (see cohesive_closure_in_range) */
double cohesive_closure_eval(const long *ia, const double *fa,
                             double R, double m, double E, double gamma, double A, double v0)
{
    long form = ia[1], n_in = ia[3], n_par = ia[4 + n_in], n_terms = ia[5 + n_in];
    const long *q = ia + 6 + n_in;
    double x[16], y;
    if (ia[0] != 2 || n_in > 16)
        return NAN;
    for (long i = 0; i < n_in; i++)
        x[i] = input_value(ia[4 + i], R, m, E, gamma, A, v0);
    if (form == 0) {            /* power: C prod x_i^p_i */
        y = fa[0];
        for (long i = 0; i < n_in; i++)
            y *= pow(x[i], fa[1 + i]);
    } else if (form == 1) {     /* exp: C exp(k x1) x2^p */
        y = fa[0] * exp(fa[1] * x[0]) * pow(x[1], fa[2]);
    } else if (form == 2) {     /* series: 1 + sum_j (-1)^j C_j x^j */
        double sign = -1.0;
        y = 1.0;
        for (long j = 0; j < n_par; j++, sign = -sign)
            y += sign * fa[j] * pow(x[0], (double)(j + 1));
    } else if (form == 3) {     /* poly: exp(sum_t c_t prod_i z_i^q_ti), z = (ln x - mu)/s */
        const double *mu = fa + n_par + 2 * n_in, *s = fa + n_par + 3 * n_in;
        double acc = 0.0;
        for (long i = 0; i < n_in; i++)
            x[i] = (log(x[i]) - mu[i]) / s[i];
        for (long t = 0; t < n_terms; t++) {
            double term = fa[t];
            for (long i = 0; i < n_in; i++)
                for (long k = 0; k < q[t * n_in + i]; k++)
                    term *= x[i];
            acc += term;
        }
        y = exp(acc);
    } else {
        return NAN;
    }
    return y * scale_value(ia[2], R, m, E, gamma, A, v0);
}

/* support-grid cell of x along one axis (log grid over [lo, hi], clamped) */
static long grid_cell(double x, double lo, double hi, long bins)
{
    double u = (log(x) - log(lo)) / (log(hi) - log(lo)) * bins;
    long c = (u == u) ? (long)floor(u) : 0;
    return c < 0 ? 0 : (c > bins - 1 ? bins - 1 : c);
}

/* 1 if the inputs lie inside the fitted region: the validity box (relative
 * tolerance 1e-12) and, for closures with a support grid, an occupied cell */
int cohesive_closure_in_range(const long *ia, const double *fa,
                              double R, double m, double E, double gamma, double A, double v0)
{
    long n_in = ia[3], n_par = ia[4 + n_in], n_terms = ia[5 + n_in];
    long bins = ia[6 + n_in + n_terms * n_in], flat = 0;
    const long *occ = ia + 7 + n_in + n_terms * n_in;
    for (long i = 0; i < n_in; i++) {
        double x = input_value(ia[4 + i], R, m, E, gamma, A, v0);
        double lo = fa[n_par + i], hi = fa[n_par + n_in + i];
        if (!(x >= lo * (1.0 - 1e-12) && x <= hi * (1.0 + 1e-12)))
            return 0;
        if (bins > 0)
            flat = flat * bins + grid_cell(x, lo, hi, bins);
    }
    return bins > 0 ? occ[flat] != 0 : 1;
}

#ifdef CLOSURE_MAIN
#include <stdio.h>
#include <stdlib.h>

/* read the flat file (ints on line 1, doubles on line 2), then points from stdin */
int main(int argc, char **argv)
{
    long ia[8192];
    double fa[4096], p[6];
    int ni = 0, nf = 0, c;
    FILE *fh;
    if (argc != 2 || !(fh = fopen(argv[1], "r"))) {
        fprintf(stderr, "usage: %s CLOSURE.flat < points\n", argv[0]);
        return 2;
    }
    while (ni < 8192 && fscanf(fh, "%ld", &ia[ni]) == 1) {
        ni++;
        while ((c = fgetc(fh)) == ' ') {}
        if (c == '\n' || c == EOF) break;
        ungetc(c, fh);
    }
    while (nf < 4096 && fscanf(fh, "%lf", &fa[nf]) == 1)
        nf++;
    fclose(fh);
    while (scanf("%lf %lf %lf %lf %lf %lf", &p[0], &p[1], &p[2], &p[3], &p[4], &p[5]) == 6)
        printf("%.17g %d\n", cohesive_closure_eval(ia, fa, p[0], p[1], p[2], p[3], p[4], p[5]),
               cohesive_closure_in_range(ia, fa, p[0], p[1], p[2], p[3], p[4], p[5]));
    return 0;
}
#endif
