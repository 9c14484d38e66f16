/* fit_trace.c - a raw force log at a known motor speed reduced to the
 * per-run numbers of the fit (fit.h, vf_trace_analyze; docs/model.md
 * section 11): the steady part, cut into actuation cycles of 2 pi / omega,
 * per-cycle mean (the period mean of eq 29, by the trapezoid rule), min
 * and max with their spread, and the cycle-averaged waveform whose min and
 * max are not biased by the sensor noise.
 */
#include "vibroforce/fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

void vf_trace_options_default(vf_trace_options *o)
{
    o->min_cycles = 20;
    o->max_truncation = 0.5;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* median of x[0..n-1] (sorts a copy in w) */
static double median(const double *x, long n, double *w)
{
    memcpy(w, x, sizeof(double) * (size_t)n);
    qsort(w, (size_t)n, sizeof *w, cmp_double);
    return n % 2 ? w[n / 2] : 0.5 * (w[n / 2 - 1] + w[n / 2]);
}

static void mean_sd(const double *x, long n, double *mean, double *sd)
{
    double s = 0.0;
    for (long i = 0; i < n; ++i)
        s += x[i];
    const double m = s / (double)n;
    double q = 0.0;
    for (long i = 0; i < n; ++i)
        q += (x[i] - m) * (x[i] - m);
    *mean = m;
    *sd = n > 1 ? sqrt(q / (double)(n - 1)) : NAN;
}

/* the force at time t by linear interpolation between samples i and i + 1 */
static double interp(const double *t, const double *f, long i, double tt)
{
    const double a = (tt - t[i]) / (t[i + 1] - t[i]);
    return f[i] + a * (f[i + 1] - f[i]);
}

/* each cycle [t0 + j T, t0 + (j + 1) T], j < ncyc: the trapezoid mean
 * of the force, its min and max */
static void cycle_stats(const double *t, const double *f, long n, double t0, double T,
                        long ncyc, double *cmean, double *cmin, double *cmax)
{
    long i = 0;
    for (long j = 0; j < ncyc; ++j) {
        const double a = t0 + (double)j * T, b = a + T;
        while (i + 1 < n && t[i + 1] <= a)
            ++i;
        double ta = a, fa = interp(t, f, i, a), integral = 0.0, lo = fa, hi = fa;
        long k = i + 1;
        for (; k < n && t[k] < b; ++k) {
            integral += 0.5 * (fa + f[k]) * (t[k] - ta);
            ta = t[k];
            fa = f[k];
            lo = fmin(lo, fa);
            hi = fmax(hi, fa);
        }
        const double fb = k < n ? interp(t, f, k - 1, b) : f[n - 1];
        integral += 0.5 * (fa + fb) * (b - ta);
        lo = fmin(lo, fb);
        hi = fmax(hi, fb);
        cmean[j] = integral / T;
        cmin[j] = lo;
        cmax[j] = hi;
    }
}

/* The steady part: the truncation d <= dmax that minimises the standard
 * error of the mean of the cycles after it, MSER(d) = sum_{j >= d}
 * (m_j - mean_d)^2 / (ncyc - d)^2 (White's marginal standard error rule):
 * a transient left in would add its spread, one cut too late only loses
 * cycles. */
static long mser_start(const double *cmean, long ncyc, long dmax)
{
    long start = 0;
    double s1 = 0.0, s2 = 0.0, best = INFINITY;
    /* suffix sums, from the end */
    for (long j = ncyc - 1; j >= 0; --j) {
        s1 += cmean[j];
        s2 += cmean[j] * cmean[j];
        const double m = (double)(ncyc - j);
        if (j > dmax || m < 2.0)
            continue;
        const double ss = fmax(0.0, s2 - s1 * s1 / m);
        const double mser = ss / (m * m);
        if (mser <= best) {
            best = mser;
            start = j;
        }
    }
    return start;
}

/* |the trapezoid mean of the force over [a, b] from every sample - the
 * same from every other sample|, and in *ns the samples inside */
static double trapezoid_gap(const double *t, const double *f, long n, double a, double b,
                            long *ns)
{
    long k0 = 0;
    while (k0 < n && t[k0] <= a)
        ++k0;
    double full = 0.0, half = 0.0, ta = a, fa = k0 ? interp(t, f, k0 - 1, a) : f[0];
    double th = ta, fh = fa;
    long k = k0;
    for (; k < n && t[k] < b; ++k) {
        full += 0.5 * (fa + f[k]) * (t[k] - ta);
        ta = t[k];
        fa = f[k];
        if ((k - k0) % 2 == 1) {
            half += 0.5 * (fh + f[k]) * (t[k] - th);
            th = t[k];
            fh = f[k];
        }
    }
    const double fb = k < n && k > 0 ? interp(t, f, k - 1, b) : f[n - 1];
    full += 0.5 * (fa + fb) * (b - ta);
    half += 0.5 * (fh + fb) * (b - th);
    *ns = k - k0;
    return fabs(full - half) / (b - a);
}

/* The least-squares slope of m[0..n) (about its mean `mean`) per index,
 * and its standard error in *se */
static double trend(const double *m, long n, double mean, double *se)
{
    const double nc = (double)n, jbar = 0.5 * (nc - 1.0);
    double sxy = 0.0, sxx = 0.0;
    for (long j = 0; j < n; ++j) {
        sxy += ((double)j - jbar) * (m[j] - mean);
        sxx += ((double)j - jbar) * ((double)j - jbar);
    }
    const double slope = sxy / sxx;
    double ss = 0.0;
    for (long j = 0; j < n; ++j) {
        const double e = m[j] - mean - slope * ((double)j - jbar);
        ss += e * e;
    }
    *se = sqrt(ss / (nc - 2.0) / sxx);
    return slope;
}

/* How far bin b's mean may sit from the waveform's extreme: half the
 * larger step to a neighbouring bin (the bins wrap round the cycle; a
 * neighbour with fewer than 2 samples is skipped over). Where the force
 * is smooth that is about f'' (width)^2; where the extreme is a slip's
 * kink, the first-order offset a kink between two bins gives. The noise's
 * share, 2 se^2 in the squared step, is taken out. */
static double bin_offset(const double *sum, const long *cnt, int B, int b, double se)
{
    int lo = b, hi = b;
    for (int s = 1; s < B; ++s)
        if (cnt[(b - s + B) % B] >= 2) {
            lo = (b - s + B) % B;
            break;
        }
    for (int s = 1; s < B; ++s)
        if (cnt[(b + s) % B] >= 2) {
            hi = (b + s) % B;
            break;
        }
    const double m = sum[b] / (double)cnt[b];
    const double d = fmax(fabs(sum[lo] / (double)cnt[lo] - m), fabs(sum[hi] / (double)cnt[hi] - m));
    const double v = d * d - 2.0 * se * se;
    return v > 0.0 ? 0.5 * sqrt(v) : 0.0;
}

static vf_status analyze(const double *t, const double *f, long n, double omega,
                         const vf_trace_options *o, vf_trace_stats *out, char *msg, size_t mn);

vf_status vf_trace_analyze(const double *t, const double *f, long n, double omega,
                           const vf_trace_options *o, vf_trace_stats *out, vf_error *err)
{
    vf_error_clear(err);
    return analyze(t, f, n, omega, o, out, vf_error_buf(err), vf_error_size(err));
}

/* The samples usable: omega > 0, at least 2 samples, finite, time increasing. */
static vf_status check_samples(const double *t, const double *f, long n, double omega, char *msg,
                               size_t mn)
{
    if (!(omega > 0.0) || !isfinite(omega)) {
        vf_msg(msg, mn, "the motor speed must be > 0 rad/s, got %g", omega);
        return VF_ERR_INVALID_INPUT;
    }
    if (n < 2) {
        vf_msg(msg, mn, "%ld sample%s: a trace needs many cycles of samples", n, n == 1 ? "" : "s");
        return VF_ERR_INVALID_INPUT;
    }
    for (long i = 0; i < n; ++i) {
        if (!isfinite(t[i]) || !isfinite(f[i])) {
            vf_msg(msg, mn, "sample %ld: time and force must be finite numbers", i + 1);
            return VF_ERR_INVALID_INPUT;
        }
        if (i && !(t[i] > t[i - 1])) {
            vf_msg(msg, mn,
                   "sample %ld: time %.17g s is not after the previous sample's %.17g s (time "
                   "must increase)",
                   i + 1, t[i], t[i - 1]);
            return VF_ERR_INVALID_INPUT;
        }
    }
    return VF_OK;
}

/* The sample rate (Hz): 1 / the median step (w: n - 1 doubles of work). */
static vf_status sample_rate(const double *t, long n, double *w, double *rate_hz)
{
    double *d = malloc(sizeof(double) * (size_t)(n - 1));
    if (!d)
        return VF_ERR_NO_MEMORY;
    for (long i = 1; i < n; ++i)
        d[i - 1] = t[i] - t[i - 1];
    *rate_hz = 1.0 / median(d, n - 1, w);
    free(d);
    return VF_OK;
}

/* The steady part (MSER), at most max_truncation of the ncyc cycles cut:
 * its first cycle in *start, cycles_used and t_steady_s in out; refused
 * with fewer than 2 cycles or fewer than min_cycles steady ones. */
static vf_status steady_window(const double *cmean, long ncyc, double t0, double T,
                               const vf_trace_options *o, vf_trace_stats *out, long *start,
                               char *msg, size_t mn)
{
    if (ncyc < 2) {
        vf_msg(msg, mn, "%ld whole actuation cycle%s in the trace: at least %ld are needed", ncyc,
               ncyc == 1 ? "" : "s", o->min_cycles);
        return VF_ERR_INVALID_INPUT;
    }
    const long first = mser_start(cmean, ncyc, (long)(o->max_truncation * (double)ncyc));
    const long used = ncyc - first;
    *start = first;
    out->cycles_used = used;
    out->t_steady_s = t0 + (double)first * T;
    if (used < o->min_cycles) {
        vf_msg(msg, mn,
               "%ld steady actuation cycle%s of %ld (from t = %.6g s): at least %ld are needed",
               used, used == 1 ? "" : "s", ncyc, out->t_steady_s, o->min_cycles);
        return VF_ERR_INVALID_INPUT;
    }
    return VF_OK;
}

/* The used cycles' means, mins and maxes (from cycle `start` on): their
 * average and sd, and the mean the fit takes with its standard error. */
static void steady_cycle_stats(const double *cmean, const double *cmin, const double *cmax,
                               long start, long used, vf_trace_stats *out)
{
    mean_sd(cmean + start, used, &out->cycle_mean_n, &out->cycle_mean_sd_n);
    mean_sd(cmin + start, used, &out->cycle_min_n, &out->cycle_min_sd_n);
    mean_sd(cmax + start, used, &out->cycle_max_n, &out->cycle_max_sd_n);
    out->mean_n = out->cycle_mean_n;
    out->mean_se_n = out->cycle_mean_sd_n / sqrt((double)used);
}

/* The steady samples folded on the motor angle: per bin the sum of the
 * forces, of their squares and the count. */
typedef struct {
    int bins;
    double sum[512], sq[512];
    long cnt[512];
} folded_wave;

/* Folds the samples in [t_steady_s, t_end) on the motor angle into one bin
 * per sample of a cycle (8 to 512). */
static void fold_samples(const double *t, const double *f, long n, double T, double t_end,
                         double spc, folded_wave *wv, vf_trace_stats *out)
{
    int B = (int)floor(spc);
    B = B < 8 ? 8 : (B > 512 ? 512 : B);
    out->bins = B;
    wv->bins = B;
    memset(wv->sum, 0, sizeof wv->sum);
    memset(wv->sq, 0, sizeof wv->sq);
    memset(wv->cnt, 0, sizeof wv->cnt);
    for (long k = 0; k < n; ++k) {
        if (t[k] < out->t_steady_s || t[k] >= t_end)
            continue;
        double ph = (t[k] - out->t_steady_s) / T;
        ph -= floor(ph);
        int bi = (int)(ph * B);
        bi = bi < 0 ? 0 : (bi >= B ? B - 1 : bi);
        wv->sum[bi] += f[k];
        wv->sq[bi] += f[k] * f[k];
        ++wv->cnt[bi];
    }
}

/* The averaged waveform's lowest and highest bins (*imin, *imax), the
 * noise from the pooled scatter in the bins and the standard error of the
 * two bins' means; refused without a bin of 2 samples. */
static vf_status wave_extremes(const folded_wave *wv, int *imin, int *imax, vf_trace_stats *out,
                               char *msg, size_t mn)
{
    double pooled = 0.0;
    long dof = 0;
    double wmin = INFINITY, wmax = -INFINITY;
    *imin = -1;
    *imax = -1;
    for (int b = 0; b < wv->bins; ++b) {
        if (wv->cnt[b] < 2)
            continue;
        const double m = wv->sum[b] / (double)wv->cnt[b];
        pooled += fmax(0.0, wv->sq[b] - (double)wv->cnt[b] * m * m);
        dof += wv->cnt[b] - 1;
        if (m < wmin) {
            wmin = m;
            *imin = b;
        }
        if (m > wmax) {
            wmax = m;
            *imax = b;
        }
    }
    if (*imin < 0 || dof < 1) {
        vf_msg(msg, mn, "too few samples in the steady part to fold them on the cycle");
        return VF_ERR_INVALID_INPUT;
    }
    out->noise_sd_n = sqrt(pooled / (double)dof);
    /* the standard error of a bin's mean from the pooled scatter */
    out->wave_min_n = wmin;
    out->wave_min_se_n = out->noise_sd_n / sqrt((double)wv->cnt[*imin]);
    out->wave_max_n = wmax;
    out->wave_max_se_n = out->noise_sd_n / sqrt((double)wv->cnt[*imax]);
    return VF_OK;
}

/* The sampling's own errors of the mean (the trapezoid gap rich over
 * rich_n samples) and of the waveform's extremes (bins imin, imax), added
 * into their standard errors. */
static void sampling_errors(double rich, long rich_n, const folded_wave *wv, int imin, int imax,
                            vf_trace_stats *out)
{
    /* the sampling's own errors, with the noise's share of each estimate
     * taken out (in variance): the Richardson difference carries
     * 0.75 sigma^2 / samples of noise, a bin difference 2 se^2 */
    {
        const double sn = out->noise_sd_n;
        const double v = rich * rich - 0.75 * sn * sn / (double)(rich_n > 0 ? rich_n : 1);
        out->sampling_mean_n = v > 0.0 ? sqrt(v) : 0.0;
        out->mean_se_n = hypot(out->mean_se_n, out->sampling_mean_n);
    }
    out->sampling_min_n = bin_offset(wv->sum, wv->cnt, wv->bins, imin, out->wave_min_se_n);
    out->sampling_max_n = bin_offset(wv->sum, wv->cnt, wv->bins, imax, out->wave_max_se_n);
    out->wave_min_se_n = hypot(out->wave_min_se_n, out->sampling_min_n);
    out->wave_max_se_n = hypot(out->wave_max_se_n, out->sampling_max_n);
}

/* The drift of the used cycles' means (cmean[0..used)): a significant one
 * into drift_n and every standard error; refused beyond 1 % of the mean. */
static vf_status check_drift(const double *cmean, long used, vf_trace_stats *out, char *msg,
                             size_t mn)
{
    /* Settled? The least-squares trend of the per-cycle means over the
     * cycles used: where it is significant (5 standard errors) and carries
     * the mean further than 3 of its own standard errors across them, the
     * push is still building up. Its last stretch (an exponential approach
     * leaves the mean within the drift of its limit once the cycles used
     * outlast its time constant) enters every standard error; a drift of
     * more than 1 % of the mean is no steady push, and the trace is
     * refused. (A truncation that keeps at least half the trace cannot see
     * that the whole trace is a transient.) */
    double se_slope;
    const double slope = trend(cmean, used, out->cycle_mean_n, &se_slope);
    const double drift = slope * ((double)used - 1.0);
    out->drift_n = 0.0;
    if (fabs(slope) > 5.0 * se_slope && fabs(drift) > 3.0 * out->mean_se_n) {
        out->drift_n = drift;
        if (fabs(drift) > 0.01 * fabs(out->mean_n)) {
            vf_msg(msg, mn,
                   "not settled: the per-cycle mean force still drifts by %.3g N (%.2g %% "
                   "of the mean) over the %ld cycles used (from t = %.6g s); record longer, "
                   "or from later",
                   drift, 100.0 * fabs(drift / out->mean_n), used, out->t_steady_s);
            return VF_ERR_INVALID_INPUT;
        }
        out->mean_se_n = hypot(out->mean_se_n, drift);
        out->wave_min_se_n = hypot(out->wave_min_se_n, drift);
        out->wave_max_se_n = hypot(out->wave_max_se_n, drift);
    }
    return VF_OK;
}

/* The checked trace cut into its ncyc cycles of T s (work arrays w: n or
 * 3 ncyc + 1 doubles, cm: 3 (ncyc + 1)): every statistic into out. */
static vf_status analyze_cycles(const double *t, const double *f, long n, double omega, double T,
                                long ncyc, double *w, double *cm, const vf_trace_options *o,
                                vf_trace_stats *out, char *msg, size_t mn)
{
    const double t0 = t[0];
    /* the sample rate: the median step */
    if (sample_rate(t, n, w, &out->sample_rate_hz) != VF_OK)
        return VF_ERR_NO_MEMORY;
    const double spc = T * out->sample_rate_hz;
    out->cycles_total = ncyc;
    if (spc < 8.0) {
        vf_msg(msg, mn,
               "%.3g samples per actuation cycle (%.6g Hz at %g rad/s): at least 8 are needed "
               "to see the cycle",
               spc, out->sample_rate_hz, omega);
        return VF_ERR_INVALID_INPUT;
    }
    double *cmean = cm, *cmin = cm + ncyc + 1, *cmax = cm + 2 * (ncyc + 1);
    cycle_stats(t, f, n, t0, T, ncyc, cmean, cmin, cmax);
    long start;
    vf_status s = steady_window(cmean, ncyc, t0, T, o, out, &start, msg, mn);
    if (s != VF_OK)
        return s;
    const long used = out->cycles_used;
    steady_cycle_stats(cmean, cmin, cmax, start, used, out);
    /* the trapezoid rule's error over the steady part: the same integral
     * from every other sample differs by about it (3 times it where the
     * force is smooth, less where the grid straddles a slip's kink) */
    long rich_n;
    const double rich = trapezoid_gap(t, f, n, out->t_steady_s, t0 + (double)ncyc * T, &rich_n);
    /* the waveform: the steady samples folded on the motor angle */
    folded_wave wv;
    fold_samples(t, f, n, T, t0 + (double)ncyc * T, spc, &wv, out);
    int imin, imax;
    s = wave_extremes(&wv, &imin, &imax, out, msg, mn);
    if (s != VF_OK)
        return s;
    sampling_errors(rich, rich_n, &wv, imin, imax, out);
    return check_drift(cmean + start, used, out, msg, mn);
}

static vf_status analyze(const double *t, const double *f, long n, double omega,
                         const vf_trace_options *o, vf_trace_stats *out, char *msg, size_t mn)
{
    memset(out, 0, sizeof *out);
    out->samples = n;
    const vf_status bad = check_samples(t, f, n, omega, msg, mn);
    if (bad != VF_OK)
        return bad;
    const double T = VF_TWO_PI / omega;
    const long ncyc = (long)floor((t[n - 1] - t[0]) / T);
    double *w = malloc(sizeof(double) * (size_t)(n > 3 * ncyc ? n : 3 * ncyc + 1));
    double *cm = malloc(sizeof(double) * (size_t)(3 * (ncyc + 1)));
    vf_status status = VF_ERR_NO_MEMORY;
    if (w && cm)
        status = analyze_cycles(t, f, n, omega, T, ncyc, w, cm, o, out, msg, mn);
    free(w);
    free(cm);
    return status;
}
