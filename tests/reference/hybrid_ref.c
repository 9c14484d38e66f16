/* hybrid_ref.c - TEST-ONLY numerical integration of the hybrid model and
 * of single phases with SUNDIALS CVODE; see hybrid_ref.h. Written from the
 * equations of motion (eqs 8-14 of the paper, docs/model.md section 3), not from
 * the library's closed forms. The friction law is that of docs/model.md
 * section 2: static coefficients for breaking away, kinetic ones while
 * slipping, each of its direction; the object has its own pair. */
#include "hybrid_ref.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#define PI 3.14159265358979323846

typedef struct {
    double M, MO, k, b, g, w, A, W;
    double mus_f, muk_f, mus_b, muk_b, omus, omuk; /* the friction law */
    double Mi, carry_s, carry_k; /* free platform's inertia, carried object's friction */
    ref_target target;
    int mM, mO, contact; /* platform/object mode -1 0 1, contact 0/1 */
    int nroots, kinds[8];
} hctx;

/* y = [xM, vM, xO, vO, integral of F] */
static double force(const hctx *c, const double *y)
{
    if (!c->contact)
        return 0.0;
    return c->k * (y[0] - y[2]) + c->b * (y[1] - y[3]);
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector dv, void *ud)
{
    const hctx *c = ud;
    const double *y = N_VGetArrayPointer(yv);
    double *d = N_VGetArrayPointer(dv);
    const double th = c->w * t;
    const double F = force(c, y);
    const double fx = c->A * sin(th), N = c->W + c->A * cos(th);
    /* kinetic friction against the direction of motion */
    const double fric = c->mM > 0 ? c->muk_f * N + c->carry_k
                        : c->mM < 0 ? -(c->muk_b * N + c->carry_k)
                                    : 0.0;
    d[0] = c->mM ? y[1] : 0.0;
    d[1] = c->mM ? (fx - F - fric) / c->Mi : 0.0;
    if (c->target == REF_OBJECT && c->mO) {
        d[2] = y[3];
        d[3] = (F - c->mO * c->omuk * c->MO * c->g) / c->MO;
    } else {
        d[2] = 0.0;
        d[3] = 0.0;
    }
    d[4] = F;
    return 0;
}

enum { K_PSTOP = 1, K_PBREAK_F, K_PBREAK_R, K_OSTOP, K_OBREAK, K_LOSS, K_MAKE, K_REENGAGE, K_GEOM };

static int roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *ud)
{
    const hctx *c = ud;
    const double *y = N_VGetArrayPointer(yv);
    const double th = c->w * t;
    const double fx = c->A * sin(th), N = c->W + c->A * cos(th);
    const double Fc = c->k * (y[0] - y[2]) + c->b * (y[1] - y[3]);
    const double F = c->contact ? Fc : 0.0;
    for (int i = 0; i < c->nroots; ++i) {
        switch (c->kinds[i]) {
        case K_PSTOP: g[i] = y[1]; break;
        case K_PBREAK_F: g[i] = c->mus_f * N + c->carry_s - (fx - F); break;
        case K_PBREAK_R: g[i] = (fx - F) + c->mus_b * N + c->carry_s; break;
        case K_OSTOP: g[i] = y[3]; break;
        case K_OBREAK: g[i] = c->omus * c->MO * c->g - F; break;
        case K_LOSS: g[i] = Fc; break;
        case K_MAKE: g[i] = y[0] - y[2]; break;
        case K_REENGAGE: g[i] = Fc; break;
        case K_GEOM: g[i] = y[0] - y[2]; break;
        default: g[i] = 1.0;
        }
    }
    return 0;
}

/* root functions and their crossing directions for the current modes */
static void setup_roots(hctx *c, const double *y, int *dirs)
{
    int n = 0;
    if (c->mM) {
        c->kinds[n] = K_PSTOP;
        dirs[n++] = c->mM > 0 ? -1 : 1;
    } else {
        c->kinds[n] = K_PBREAK_F;
        dirs[n++] = -1;
        c->kinds[n] = K_PBREAK_R;
        dirs[n++] = -1;
    }
    if (c->target == REF_OBJECT) {
        if (c->mO) {
            c->kinds[n] = K_OSTOP;
            dirs[n++] = c->mO > 0 ? -1 : 1;
        } else if (c->contact) {
            c->kinds[n] = K_OBREAK;
            dirs[n++] = -1;
        }
    }
    if (c->target != REF_NONE && c->target != REF_CARRY) {
        if (c->contact) {
            c->kinds[n] = K_LOSS;
            dirs[n++] = -1;
        } else if (y[0] - y[2] > 0.0) {
            c->kinds[n] = K_REENGAGE;
            dirs[n++] = 1;
            c->kinds[n] = K_GEOM;
            dirs[n++] = -1;
        } else {
            c->kinds[n] = K_MAKE;
            dirs[n++] = 1;
        }
    }
    c->nroots = n;
}

static int platform_at_rest(const hctx *c, double th, double F)
{
    const double net = c->A * sin(th) - F, N = c->W + c->A * cos(th);
    return net > c->mus_f * N + c->carry_s ? 1 : (net < -c->mus_b * N - c->carry_s ? -1 : 0);
}

void ref_simulate(const vf_params *p, ref_target target, double gap, long cycles,
                  long tail, double rtol, ref_event_cb cb, void *user,
                  ref_summary *out)
{
    memset(out, 0, sizeof *out);
    hctx c;
    c.M = p->M_kg;
    c.MO = p->object_mass_kg;
    c.k = p->k_n_per_m;
    c.b = p->b_n_s_per_m;
    c.mus_f = p->mu_static_forward;
    c.muk_f = p->mu_kinetic_forward;
    c.mus_b = p->mu_static_backward;
    c.muk_b = p->mu_kinetic_backward;
    c.omus = p->object_mu_static;
    c.omuk = p->object_mu_kinetic;
    c.g = p->g_m_s2;
    c.w = p->omega_rad_s;
    c.A = 2.0 * p->m_kg * p->r_m * c.w * c.w;
    c.W = (p->M_kg + 2.0 * p->m_kg) * p->g_m_s2;
    c.target = target;
    c.Mi = target == REF_CARRY ? c.M + c.MO : c.M;
    c.carry_s = target == REF_CARRY ? c.omus * c.MO * c.g : 0.0;
    c.carry_k = target == REF_CARRY ? c.omuk * c.MO * c.g : 0.0;
    c.mM = 0;
    c.mO = 0;
    c.contact = 0;

    SUNContext sun;
    if (SUNContext_Create(NULL, &sun) != 0)
        return;
    N_Vector y = N_VNew_Serial(5, sun), atol = N_VNew_Serial(5, sun);
    double *yd = N_VGetArrayPointer(y), *ad = N_VGetArrayPointer(atol);
    yd[0] = -gap;
    yd[1] = yd[2] = yd[3] = yd[4] = 0.0;
    ad[0] = ad[2] = 1e-17;
    ad[1] = ad[3] = 1e-15;
    ad[4] = 1e-17;
    void *mem = CVodeCreate(CV_ADAMS, sun);
    SUNMatrix J = SUNDenseMatrix(5, 5, sun);
    SUNLinearSolver LS = SUNLinSol_Dense(y, J, sun);
    CVodeInit(mem, rhs, 0.0, y);
    CVodeSVtolerances(mem, rtol, atol);
    CVodeSetLinearSolver(mem, LS, J);
    CVodeSetUserData(mem, &c);
    CVodeSetMaxNumSteps(mem, 10000000);
    /* while stuck the right side is 0 and CVODE's steps would grow without
     * bound, stepping over the sign changes of the friction margins */
    CVodeSetMaxStep(mem, 2.0 * PI / c.w / 64.0);
    int dirs[8];
    setup_roots(&c, yd, dirs);
    CVodeRootInit(mem, c.nroots, roots);
    CVodeSetRootDirection(mem, dirs);

    const double T = 2.0 * PI / c.w;
    double t = 0.0, I_tail = 0.0, x_tail = yd[0];
    int apart = gap > 0.0; /* the tip is off the object since the last separation */
    const long tail_start = cycles - tail;
    out->ok = 1;
    for (long cyc = 0; cyc < cycles; ++cyc) {
        if (cyc == tail_start) {
            I_tail = yd[4];
            x_tail = yd[0];
        }
        const double tout = (cyc + 1) * T;
        while (t < tout) {
            const int flag = CVode(mem, tout, y, &t, CV_NORMAL);
            if (flag < 0) {
                out->ok = 0;
                goto done;
            }
            if (flag != CV_ROOT_RETURN)
                break;
            int found[8] = {0};
            CVodeGetRootInfo(mem, found);
            int kind = 0;
            for (int i = 0; i < c.nroots; ++i)
                if (found[i]) {
                    kind = c.kinds[i];
                    break;
                }
            const double th = c.w * t;
            int ev = 0;
            switch (kind) {
            case K_PSTOP:
                yd[1] = 0.0;
                c.mM = platform_at_rest(&c, th, force(&c, yd) > 0 ? force(&c, yd) : 0.0);
                ev = 1;
                break;
            case K_PBREAK_F:
                c.mM = 1;
                ev = 2;
                break;
            case K_PBREAK_R:
                c.mM = -1;
                ev = 2;
                break;
            case K_OSTOP: {
                yd[3] = 0.0;
                const double F = force(&c, yd);
                c.mO = F > c.omus * c.MO * c.g ? 1 : 0;
                ev = 3;
                break;
            }
            case K_OBREAK:
                c.mO = 1;
                ev = 4;
                break;
            case K_LOSS:
                c.contact = 0;
                out->contact_losses++;
                if (yd[0] - yd[2] <= 0.0 && !apart) { /* b = 0: d and F reach 0 together */
                    apart = 1;
                    out->separations++;
                }
                ev = 5;
                break;
            case K_MAKE:
            case K_REENGAGE:
                c.contact = 1;
                apart = 0;
                ev = 6;
                break;
            case K_GEOM: /* d fell through 0 out of contact */
                if (!apart) {
                    apart = 1;
                    out->separations++;
                }
                break;
            default:
                break;
            }
            /* a stuck body may break when the force jumps (impact) */
            if (kind != K_PBREAK_F && kind != K_PBREAK_R && kind != K_PSTOP && c.mM == 0) {
                const int m2 = platform_at_rest(&c, th, force(&c, yd));
                if (m2)
                    c.mM = m2;
            }
            if (c.target == REF_OBJECT && kind != K_OBREAK && kind != K_OSTOP && c.mO == 0 &&
                force(&c, yd) > c.omus * c.MO * c.g)
                c.mO = 1;
            /* touching (d = 0) and starting to move in: CVODE does not report
             * a root function that is exactly 0 where it is re-initialised */
            if (c.target != REF_NONE && c.target != REF_CARRY && !c.contact &&
                yd[0] - yd[2] == 0.0 &&
                yd[1] - yd[3] == 0.0 && (c.mM > 0 || c.mO < 0)) {
                c.contact = 1;
            }
            if (ev) {
                out->events++;
                if (cb) {
                    ref_event e = {t, th, ev, c.mM, yd[0], yd[1]};
                    cb(user, &e);
                }
            }
            CVodeReInit(mem, t, y);
            CVodeSetMaxStep(mem, 2.0 * PI / c.w / 64.0);
            setup_roots(&c, yd, dirs);
            CVodeRootInit(mem, c.nroots, roots);
            CVodeSetRootDirection(mem, dirs);
        }
    }
    out->force_mean_n = (yd[4] - I_tail) / (tail * T);
    out->drift_per_cycle_m = (yd[0] - x_tail) / tail;
    out->x_platform_end_m = yd[0];
    out->x_object_end_m = yd[2];
done:
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&sun);
}

typedef struct {
    double m, c, k, F0, Fc, Fs, w, th0;
} osc;

static int osc_rhs(sunrealtype t, N_Vector yv, N_Vector dv, void *ud)
{
    const osc *o = ud;
    const double *y = N_VGetArrayPointer(yv);
    double *d = N_VGetArrayPointer(dv);
    d[0] = y[1];
    const double th = o->th0 + o->w * t;
    d[1] = (o->F0 + o->Fc * cos(th) + o->Fs * sin(th) - o->c * y[1] - o->k * y[0]) / o->m;
    d[2] = y[0];
    return 0;
}

int ref_oscillator(double m, double c, double k, double F0, double Fc, double Fs,
                   double w, double th0, double y0, double v0, const double *t,
                   int n, double rtol, double *out, double *integral)
{
    osc o = {m, c, k, F0, Fc, Fs, w, th0};
    SUNContext sun;
    if (SUNContext_Create(NULL, &sun) != 0)
        return -1;
    N_Vector y = N_VNew_Serial(3, sun), atol = N_VNew_Serial(3, sun);
    double *yd = N_VGetArrayPointer(y), *ad = N_VGetArrayPointer(atol);
    yd[0] = y0;
    yd[1] = v0;
    yd[2] = 0.0;
    const double sx = fabs(y0) + fabs(F0 / (k > 0 ? k : m)) + 1e-300;
    ad[0] = 1e-16 * sx;
    ad[1] = 1e-16 * sx * (w + sqrt(k / m) + c / m + 1.0);
    ad[2] = 1e-16 * sx * (t[n - 1] + 1e-300);
    void *mem = CVodeCreate(CV_ADAMS, sun);
    SUNMatrix J = SUNDenseMatrix(3, 3, sun);
    SUNLinearSolver LS = SUNLinSol_Dense(y, J, sun);
    CVodeInit(mem, osc_rhs, 0.0, y);
    CVodeSVtolerances(mem, rtol, atol);
    CVodeSetLinearSolver(mem, LS, J);
    CVodeSetUserData(mem, &o);
    CVodeSetMaxNumSteps(mem, 10000000);
    int rc = 0;
    double tt = 0.0;
    for (int i = 0; i < n; ++i) {
        if (t[i] > tt && CVode(mem, t[i], y, &tt, CV_NORMAL) < 0) {
            rc = -1;
            break;
        }
        double d[3];
        N_Vector dv = N_VMake_Serial(3, d, sun);
        osc_rhs(tt, y, dv, &o);
        N_VDestroy(dv);
        out[3 * i + 0] = yd[0];
        out[3 * i + 1] = yd[1];
        out[3 * i + 2] = d[1];
        if (integral)
            integral[i] = yd[2];
    }
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(y);
    N_VDestroy(atol);
    SUNContext_Free(&sun);
    return rc;
}

typedef struct {
    double rho, mu;
} slipc;

static int slip_rhs(sunrealtype th, N_Vector yv, N_Vector dv, void *ud)
{
    const slipc *s = ud;
    (void)yv;
    double *d = N_VGetArrayPointer(dv);
    d[0] = s->rho * (sin(th) - s->mu * cos(th)) - s->mu;
    return 0;
}

static int slip_root(sunrealtype th, N_Vector yv, sunrealtype *g, void *ud)
{
    (void)th;
    (void)ud;
    g[0] = N_VGetArrayPointer(yv)[0];
    return 0;
}

double ref_free_slip_end(double rho, double mu, double theta_s, double rtol)
{
    slipc s = {rho, mu};
    SUNContext sun;
    SUNContext_Create(NULL, &sun);
    N_Vector y = N_VNew_Serial(1, sun);
    N_VGetArrayPointer(y)[0] = 0.0;
    void *mem = CVodeCreate(CV_ADAMS, sun);
    SUNMatrix J = SUNDenseMatrix(1, 1, sun);
    SUNLinearSolver LS = SUNLinSol_Dense(y, J, sun);
    CVodeInit(mem, slip_rhs, theta_s, y);
    CVodeSStolerances(mem, rtol, 1e-18);
    CVodeSetLinearSolver(mem, LS, J);
    CVodeSetUserData(mem, &s);
    CVodeSetMaxNumSteps(mem, 1000000);
    CVodeSetMaxStep(mem, 2.0 * PI / 64.0);
    CVodeRootInit(mem, 1, slip_root);
    int dir = -1;
    CVodeSetRootDirection(mem, &dir);
    double th = theta_s, end = NAN;
    /* the velocity starts at 0 and first grows; skip the start */
    const int flag = CVode(mem, theta_s + 4.0 * 2.0 * PI, y, &th, CV_NORMAL);
    if (flag == CV_ROOT_RETURN)
        end = th;
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(y);
    SUNContext_Free(&sun);
    return end;
}
