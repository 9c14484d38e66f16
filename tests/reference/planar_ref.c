/* planar_ref.c - TEST-ONLY regularised integration of the planar platform;
 * see planar_ref.h. Written from the force and moment balances, not from
 * src/planar_model.c. */
#include "planar_ref.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

typedef struct {
    double M, I, m, r, g, wd, we, sd, ph, h0, xm, ym;
    double px[3], py[3]; /* contact points in the body frame */
    double Rk, ck;       /* friction: N (ck e_x - Rk u_hat), e_x the body's x axis */
    double eps;
} rctx;

/* Solve the 3 x 3 system a x = b by Gaussian elimination with pivoting. */
static void solve3(double a[3][3], double b[3], double x[3])
{
    for (int c = 0; c < 3; ++c) {
        int p = c;
        for (int r = c + 1; r < 3; ++r)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        for (int k = 0; k < 3; ++k) {
            const double t = a[c][k];
            a[c][k] = a[p][k];
            a[p][k] = t;
        }
        const double tb = b[c];
        b[c] = b[p];
        b[p] = tb;
        for (int r = c + 1; r < 3; ++r) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < 3; ++k)
                a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = 2; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < 3; ++k)
            s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
}

/* Body-frame drive force (fx, 0), moment about z and the normal reactions. */
static void drive(const rctx *c, double t, double *fx, double *mz, double N[3])
{
    const double thd = c->sd * (c->wd * t + c->ph), the = c->we * t;
    /* each motor: the force of its rotor on the body at (xm, +-ym, h0):
     * horizontal m w^2 (position of the mass along x), vertical the mass's
     * weight and m w^2 r cos; and the stator's reaction torque about the
     * motor axis (y), m g (mass offset along x), holding the mass at speed */
    const double pxd = -c->r * sin(thd), pxe = c->r * sin(the); /* mass offsets along x */
    const double fd[3] = {c->m * c->wd * c->wd * pxd, 0.0,
                          -(c->m * c->g + c->m * c->r * c->wd * c->wd * cos(thd))};
    const double fe[3] = {c->m * c->we * c->we * pxe, 0.0,
                          -(c->m * c->g + c->m * c->r * c->we * c->we * cos(the))};
    const double pd[3] = {c->xm, c->ym, c->h0}, pe[3] = {c->xm, -c->ym, c->h0};
    /* moments about the floor origin: r x f */
    double Mx = 0, My = 0;
    Mx += pd[1] * fd[2] - pd[2] * fd[1];
    My += pd[2] * fd[0] - pd[0] * fd[2];
    Mx += pe[1] * fe[2] - pe[2] * fe[1];
    My += pe[2] * fe[0] - pe[0] * fe[2];
    My += c->m * c->g * pxd + c->m * c->g * pxe; /* stator torques */
    *mz = pd[0] * fd[1] - pd[1] * fd[0] + pe[0] * fe[1] - pe[1] * fe[0];
    *fx = fd[0] + fe[0];
    /* statics: sum N = weight + downward motor forces; the normals' moments
     * (x: y_i N_i, y: -x_i N_i) cancel those of the rest (the platform's
     * weight acts at the origin's vertical) */
    double a[3][3] = {{1, 1, 1}, {c->py[0], c->py[1], c->py[2]}, {-c->px[0], -c->px[1], -c->px[2]}};
    double b[3] = {c->M * c->g - fd[2] - fe[2], -Mx, -My};
    solve3(a, b, N);
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector dv, void *ud)
{
    const rctx *c = ud;
    const double *y = N_VGetArrayPointer(yv); /* X Y psi VX VY Om */
    double *d = N_VGetArrayPointer(dv);
    double fx, mz, N[3];
    drive(c, t, &fx, &mz, N);
    const double cp = cos(y[2]), sp = sin(y[2]);
    double FX = cp * fx, FY = sp * fx, T = mz;
    for (int i = 0; i < 3; ++i) {
        const double rx = cp * c->px[i] - sp * c->py[i], ry = sp * c->px[i] + cp * c->py[i];
        const double ux = y[3] - y[5] * ry, uy = y[4] + y[5] * rx;
        const double n = sqrt(ux * ux + uy * uy + c->eps * c->eps);
        const double gx = N[i] * (c->ck * cp - c->Rk * ux / n);
        const double gy = N[i] * (c->ck * sp - c->Rk * uy / n);
        FX += gx;
        FY += gy;
        T += rx * gy - ry * gx;
    }
    d[0] = y[3];
    d[1] = y[4];
    d[2] = y[5];
    d[3] = FX / c->M;
    d[4] = FY / c->M;
    d[5] = T / c->I;
    return 0;
}

void planar_ref_run(const vf_params *p, const vf_planar *pl, long cycles, double eps_m_s,
                    double rtol, planar_ref_pose *out)
{
    out->ok = 0;
    out->steps = 0;
    rctx c;
    c.M = p->M_kg;
    c.m = p->m_kg;
    c.r = p->r_m;
    c.g = p->g_m_s2;
    c.I = pl->inertia_kg_m2 > 0.0 ? pl->inertia_kg_m2 : p->M_kg * pl->l_m * pl->l_m / 12.0;
    c.wd = pl->omega_d_rad_s;
    c.we = pl->omega_e_rad_s;
    c.sd = pl->sense == VF_SENSE_SAME ? 1.0 : -1.0;
    c.ph = pl->phase_rad;
    c.h0 = pl->h0_m;
    c.xm = pl->motor_x_m;
    c.ym = pl->motor_y_m;
    /* equilateral triangle of side l centred on the origin, A in front */
    const double l = pl->l_m, R = l / sqrt(3.0);
    c.px[0] = R;
    c.py[0] = 0.0;
    c.px[1] = -R / 2.0;
    c.py[1] = l / 2.0;
    c.px[2] = -R / 2.0;
    c.py[2] = -l / 2.0;
    /* forward slip meets mu_f, backward mu_b: N (ck e_x - Rk u_hat) */
    c.Rk = 0.5 * (p->mu_kinetic_forward + p->mu_kinetic_backward);
    c.ck = 0.5 * (p->mu_kinetic_backward - p->mu_kinetic_forward);
    c.eps = eps_m_s;
    SUNContext sun;
    if (SUNContext_Create(NULL, &sun) != 0)
        return;
    N_Vector y = N_VNew_Serial(6, sun), av = N_VNew_Serial(6, sun);
    for (int i = 0; i < 6; ++i)
        NV_Ith_S(y, i) = 0.0;
    const double vs = 2.0 * p->m_kg * p->r_m * fmax(c.wd, c.we) / p->M_kg;
    for (int i = 0; i < 3; ++i) {
        NV_Ith_S(av, i) = 1e-13 * vs / fmax(c.wd, c.we);
        NV_Ith_S(av, 3 + i) = 1e-3 * eps_m_s;
    }
    NV_Ith_S(av, 2) /= R;
    NV_Ith_S(av, 5) /= R;
    void *mem = CVodeCreate(CV_BDF, sun);
    SUNMatrix J = SUNDenseMatrix(6, 6, sun);
    SUNLinearSolver LS = SUNLinSol_Dense(y, J, sun);
    CVodeInit(mem, rhs, 0.0, y);
    CVodeSVtolerances(mem, rtol, av);
    CVodeSetLinearSolver(mem, LS, J);
    CVodeSetUserData(mem, &c);
    CVodeSetMaxNumSteps(mem, 100000000L);
    CVodeSetMaxStep(mem, 2.0 * 3.14159265358979323846 / fmax(c.wd, c.we) / 64.0);
    const double tend = cycles * 2.0 * 3.14159265358979323846 / c.we;
    CVodeSetStopTime(mem, tend);
    sunrealtype t = 0.0;
    const int flag = CVode(mem, tend, y, &t, CV_NORMAL);
    if (flag >= 0) {
        out->ok = 1;
        out->x_m = NV_Ith_S(y, 0);
        out->y_m = NV_Ith_S(y, 1);
        out->yaw_rad = NV_Ith_S(y, 2);
    }
    long ns = 0;
    CVodeGetNumSteps(mem, &ns);
    out->steps = ns;
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(y);
    N_VDestroy(av);
    SUNContext_Free(&sun);
}
