/* The ballbot plant's right-hand side (docs/MODEL.md, eq. 2-7 with Pham's friction terms) and one
 * classic RK4 step, written by hand in plain C as a C user would: constants of the parameter set
 * precomputed once, state and inputs in arrays, no allocation. It is the anchor of the plant-step
 * benchmark (benches/plant_step.rs): the FMU's fmi2DoStep is measured against it in one process.
 *
 * State order: theta_x, omega_x, y_k, v_y, theta_y, omega_y, x_k, v_x, theta_z, omega_z.
 * Input order: psi_ddot_1..3, tau_1..3, F_x, F_y, T_z. */
#include <math.h>

typedef struct {
    /* Parameters, in the plant FMU's names. */
    double alpha, beta, g, r_k, r_w, M_k, M_b, J_k, J_b, J_w, G_x, G_y, G_z, Q_z, B_vk, l, b_r,
        d_k, d_r, coulomb_speed;
    /* Precomputed by plant_c_prepare. */
    double J[3][3], JinvT[3][3], m11, m22, m12_wheel, mbl;
} plant_c;

static void invert3(const double a[3][3], double out[3][3]) {
    double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    out[0][0] = c00 / det;
    out[1][0] = c01 / det;
    out[2][0] = c02 / det;
    out[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
    out[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
    out[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
    out[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
    out[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
    out[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
}

void plant_c_prepare(plant_c *p) {
    double jinv[3][3];
    for (int i = 0; i < 3; i++) {
        jinv[i][0] = cos(p->alpha) * cos(i * p->beta);
        jinv[i][1] = cos(p->alpha) * sin(i * p->beta);
        jinv[i][2] = -sin(p->alpha);
    }
    invert3(jinv, p->J);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) p->JinvT[i][j] = jinv[j][i];
    p->m11 = p->J_k / (p->r_k * p->r_k) + p->J_w / (p->r_w * p->r_w) + p->M_k + p->M_b;
    p->m22 = p->J_b + p->M_b * p->l * p->l + p->J_w * p->r_k * p->r_k / (p->r_w * p->r_w);
    p->m12_wheel = p->J_w * p->r_k / (p->r_w * p->r_w);
    p->mbl = p->M_b * p->l;
}

static double coulomb(double d, double s, double scale) { return d == 0.0 ? 0.0 : d * tanh(s / scale); }

/* [pos'', theta''] of one vertical plane. */
static void plane(const plant_c *p, double th, double om, double v, double tau, double force,
                  double *pos_dd, double *th_dd) {
    double s = sin(th), c = cos(th);
    double r0 = tau / p->r_w + p->mbl * s * om * om - (p->B_vk * v + coulomb(p->d_k, v, p->coulomb_speed)) + force;
    double r1 = -p->r_k / p->r_w * tau + p->mbl * p->g * s - (p->b_r * om + coulomb(p->d_r, om, p->coulomb_speed)) +
                force * p->l * c;
    double m12 = p->mbl * c - p->m12_wheel;
    double det = p->m11 * p->m22 - m12 * m12;
    *pos_dd = (p->m22 * r0 - m12 * r1) / det;
    *th_dd = (p->m11 * r1 - m12 * r0) / det;
}

static void rhs(const plant_c *p, const double x[10], const double u[9], double dx[10]) {
    double a[3], t[3];
    for (int i = 0; i < 3; i++) {
        a[i] = p->J[i][0] * u[0] + p->J[i][1] * u[1] + p->J[i][2] * u[2];
        t[i] = p->JinvT[i][0] * u[3] + p->JinvT[i][1] * u[4] + p->JinvT[i][2] * u[5];
    }
    double tau_x = p->G_x * a[0] + t[0], tau_y = p->G_y * a[1] + t[1], tau_z = p->G_z * a[2] + t[2];
    dx[0] = x[1];
    dx[2] = x[3];
    plane(p, x[0], x[1], x[3], tau_x, u[7], &dx[3], &dx[1]);
    dx[4] = x[5];
    dx[6] = x[7];
    plane(p, x[4], x[5], x[7], tau_y, u[6], &dx[7], &dx[5]);
    dx[8] = x[9];
    dx[9] = p->Q_z * (tau_z + u[8]);
}

/* One classic RK4 step of size h, inputs held. */
void plant_c_rk4_step(const plant_c *p, double x[10], const double u[9], double h) {
    double k1[10], k2[10], k3[10], k4[10], xs[10];
    rhs(p, x, u, k1);
    for (int i = 0; i < 10; i++) xs[i] = x[i] + 0.5 * h * k1[i];
    rhs(p, xs, u, k2);
    for (int i = 0; i < 10; i++) xs[i] = x[i] + 0.5 * h * k2[i];
    rhs(p, xs, u, k3);
    for (int i = 0; i < 10; i++) xs[i] = x[i] + h * k3[i];
    rhs(p, xs, u, k4);
    for (int i = 0; i < 10; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}
