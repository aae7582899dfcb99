/* Build-time generator of the similarity law's tables (similarity.h): for
 * the lower edge and the gap (both measured in the same runs) the pressure
 * table at the standard rest opening and the rest table over u = a0 / p
 * (a01 = a02), and for the gap the two-dimensional table over (u1, u2) =
 * (a01, a02) / p. Every sweep continues each steady state from the last;
 * independent sweeps and the columns of the 2D table run on threads, and
 * the output does not depend on how many. Writes a C file with the
 * tables. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "glissando/similarity.h"

/* Pressures in cm H2O: log-spaced from just above the phonation threshold
 * (about 2.33 cm H2O) to 60. */
#define N_POINTS 121
#define P_MIN_CMH2O 2.4
#define P_MAX_CMH2O 60.0
/* A finer step than the default, so the table is the model's, not RK4's. */
#define STEP_S 2.5e-6

/* The rest table's sweep: a0 in steps of REST_STEP_M2 at P_REF. */
#define N_REST 200
#define P_REF_CMH2O 8.0
#define REST_STEP_M2 0.125e-6 /* pressed */
#define REST_STEP_OPEN_M2 0.2e-6

/* The 2D table's grid, the same on both axes, in mm^2 per cm H2O: u =
 * (i - U_ZERO) U_STEP, so the diagonal u2 = u1 and the origin are grid
 * points. Measured at P_REF with the fit's own default step (the table's
 * RK4 error is then the fit's; on the diagonal it is within 0.2 % of the
 * 2.5 us rest table), a
 * state counting as steady when its peak and f0 change by less than
 * GRID_TOL between windows (at 10 us the hard step's contacts make every
 * cycle differ a little, see gls_similarity_measure_point_tol), and as not
 * tabulated if it has not within GRID_MAX_S model seconds. */
#define N_U 41
#define U_ZERO 10
#define U_STEP 0.1
#define N_GRID (N_U * N_U)
#define GRID_STEP_S 10e-6
#define GRID_TOL 1e-3
#define GRID_MAX_S 6.0
/* Continuation steps along the diagonal (per grid step), the most
 * substeps tried when a grid step loses the oscillation, and the most
 * rounds of the flood (continuation sideways into the points the columns
 * did not reach). */
#define DIAG_SUBSTEPS 4
#define GRID_SUBSTEPS 2
#define FLOOD_ROUNDS 8

/* mm^2 per cm H2O to m^2 per Pa. */
#define U_SI(u) ((u) * 1e-6 / GLS_PA_PER_CMH2O)

/* The pressure tables: f0 and, per observable (GLS_OBSERVABLE_*), the peak
 * and the minimum. */
typedef struct {
    double p[N_POINTS], f[N_POINTS], h[2][N_POINTS], lo[2][N_POINTS];
    int failed;
} pressure_job;

/* One half of the rest sweep (pressed or open), in sweep order, and the
 * rest tables in increasing u: f0 and per observable peak / p, min / p and
 * the open quotient. */
typedef struct {
    double u[N_REST], f[N_REST], k[2][N_REST], mn[2][N_REST], oq[2][N_REST];
    size_t n;
} rest_rows;

typedef struct {
    rest_rows half[2]; /* 0 pressed (a0 <= 0), 1 open */
    rest_rows table;
} rest_job;

/* The gap's 2D table, row-major [i1 * N_U + i2], NaN where not reached,
 * with the steady state at each point reached (the seed of its
 * neighbours), and a round of the flood: the points tried, the neighbour
 * each continues from, and what they gave. */
typedef struct {
    double u[N_U];
    double f[N_GRID], k[N_GRID], mn[N_GRID], oq[N_GRID];
    double y[N_GRID][GLS_STATE_DIM];
    unsigned char tried[N_GRID];
    int front[N_GRID], from[N_GRID];
    int n_front;
    double front_y[N_GRID][GLS_STATE_DIM];
    gls_similarity_point front_pt[N_GRID];
    int front_ok[N_GRID];
} grid_job;

/* A start 0.1 mm open on both sides, so the flow can start the folds. */
static void start_state(double *y)
{
    for (size_t i = 0; i < GLS_STATE_DIM; i++)
        y[i] = 0.0;
    y[GLS_IDX(0, GLS_STATE_X1)] = y[GLS_IDX(1, GLS_STATE_X1)] = 1e-4;
}

/* The pressure tables: from high to low pressure. */
static void pressure_sweep(pressure_job *j)
{
    const gls_model_params mp = gls_model_params_standard();
    double y[GLS_STATE_DIM];
    start_state(y);
    for (int i = N_POINTS - 1; i >= 0; i--) {
        const double pc = P_MIN_CMH2O *
                          pow(P_MAX_CMH2O / P_MIN_CMH2O, (double)i / (N_POINTS - 1));
        j->p[i] = pc * GLS_PA_PER_CMH2O;
        gls_similarity_point pt[2];
        const gls_status st =
            gls_similarity_measure_point_all(&mp, j->p[i], STEP_S, 30.0, y, pt);
        if (st != GLS_OK) {
            fprintf(stderr, "gen_similarity: p = %g cm H2O: %s\n", pc,
                    gls_strerror(st));
            j->failed = 1;
            return;
        }
        j->f[i] = pt[0].f0_hz;
        for (int o = 0; o < 2; o++) {
            j->h[o][i] = pt[o].peak_m;
            j->lo[o][i] = pt[o].min_m;
        }
    }
}

/* One state of the rest sweep at rest opening a0 (continuing from y) into
 * row i of t. Returns the measurement's status. */
static gls_status rest_point(gls_model_params mp, double a0, double *y, size_t i,
                             rest_rows *t)
{
    const double p = P_REF_CMH2O * GLS_PA_PER_CMH2O;
    mp.a01_m2 = mp.a02_m2 = a0;
    gls_similarity_point pt[2];
    const gls_status st = gls_similarity_measure_point_all(&mp, p, STEP_S, 30.0, y, pt);
    if (st == GLS_OK) {
        t->u[i] = a0 / p;
        t->f[i] = pt[0].f0_hz;
        for (int o = 0; o < 2; o++) {
            t->k[o][i] = pt[o].peak_m / p;
            t->mn[o][i] = pt[o].min_m / p;
            t->oq[o][i] = pt[o].open_quotient;
        }
    }
    return st;
}

/* Half of the rest sweep at P_REF: pressed (open = 0) from a0 = 0 down
 * until the oscillation dies, or open from the first step up to the
 * reach of the pressure table (u = a0_std / p_min). */
static void rest_half(rest_job *j, int open)
{
    const gls_model_params mp = gls_model_params_standard();
    const double p = P_REF_CMH2O * GLS_PA_PER_CMH2O;
    const double u_max = mp.a01_m2 / (P_MIN_CMH2O * GLS_PA_PER_CMH2O);
    rest_rows *t = &j->half[open];
    double y[GLS_STATE_DIM];
    start_state(y);
    for (size_t i = open ? 1 : 0; t->n < N_REST / 2; i++) {
        const double a0 = open ? (double)i * REST_STEP_OPEN_M2 : -(double)i * REST_STEP_M2;
        if (open && a0 / p > u_max)
            break;
        if (rest_point(mp, a0, y, t->n, t) != GLS_OK)
            break;
        t->n++;
    }
}

/* Row i of a into row n of b. */
static void rest_copy(const rest_rows *a, size_t i, rest_rows *b, size_t n)
{
    b->u[n] = a->u[i];
    b->f[n] = a->f[i];
    for (int o = 0; o < 2; o++) {
        b->k[o][n] = a->k[o][i];
        b->mn[o][n] = a->mn[o][i];
        b->oq[o][n] = a->oq[o][i];
    }
}

/* The two halves into the table in increasing u. Returns 0, or 1 if a
 * half is too short. */
static int rest_merge(rest_job *j)
{
    const size_t nd = j->half[0].n, nu = j->half[1].n;
    if (nd < 8 || nu < 8) {
        fprintf(stderr, "gen_similarity: rest sweep reached only %zu pressed and "
                "%zu open states\n", nd, nu);
        return 1;
    }
    size_t n = 0;
    for (size_t i = nd; i-- > 0; n++)
        rest_copy(&j->half[0], i, &j->table, n);
    for (size_t i = 0; i < nu; i++, n++)
        rest_copy(&j->half[1], i, &j->table, n);
    j->table.n = n;
    return 0;
}

/* One steady state of the gap at (u1, u2) (mm^2 per cm H2O), continuing
 * from y. */
static gls_status grid_measure(double u1, double u2, double *y,
                               gls_similarity_point *pt)
{
    const double p = P_REF_CMH2O * GLS_PA_PER_CMH2O;
    gls_model_params mp = gls_model_params_standard();
    mp.a01_m2 = U_SI(u1) * p;
    mp.a02_m2 = U_SI(u2) * p;
    return gls_similarity_measure_point_tol(&mp, GLS_OBSERVABLE_GAP, p, GRID_STEP_S,
                                            GRID_MAX_S, GRID_TOL, y, pt);
}

/* The u (mm^2 per cm H2O) of grid index i. */
static double grid_u(int i)
{
    return U_STEP * (i - U_ZERO);
}

/* Continuation from (u1a, u2a) (state y) to (u1b, u2b): in one step, or if
 * the oscillation is lost, in 2, 3, ... GRID_SUBSTEPS steps from the same
 * start. On success y is the final state. */
static gls_status grid_continue(double u1a, double u2a, double u1b, double u2b,
                                double *y, gls_similarity_point *pt)
{
    gls_status st = GLS_ENODATA;
    for (int n = 1; n <= GRID_SUBSTEPS && st != GLS_OK; n++) {
        double yt[GLS_STATE_DIM];
        memcpy(yt, y, sizeof yt);
        st = GLS_OK;
        for (int k = 1; k <= n && st == GLS_OK; k++)
            st = grid_measure(u1a + (u1b - u1a) * k / n, u2a + (u2b - u2a) * k / n,
                              yt, pt);
        if (st == GLS_OK)
            memcpy(y, yt, sizeof yt);
    }
    return st;
}

static void grid_store(grid_job *g, int c, const gls_similarity_point *pt,
                       const double *y)
{
    const double p = P_REF_CMH2O * GLS_PA_PER_CMH2O;
    g->f[c] = pt->f0_hz;
    g->k[c] = pt->peak_m / p;
    g->mn[c] = pt->min_m / p;
    g->oq[c] = pt->open_quotient;
    memcpy(g->y[c], y, sizeof g->y[c]);
    g->tried[c] = 1;
}

/* The diagonal u2 = u1 from 0 in direction di (+1 open, -1 pressed),
 * DIAG_SUBSTEPS states per grid step, until the oscillation dies: the
 * states that seed the columns. The open sweep stores the origin. */
static void grid_diagonal(grid_job *g, int di)
{
    double y[GLS_STATE_DIM];
    start_state(y);
    gls_similarity_point pt;
    if (grid_measure(0.0, 0.0, y, &pt) != GLS_OK)
        return;
    if (di > 0)
        grid_store(g, U_ZERO * N_U + U_ZERO, &pt, y);
    for (int i = U_ZERO + di; i >= 0 && i < N_U; i += di) {
        gls_status st = GLS_OK;
        for (int k = 1; k <= DIAG_SUBSTEPS && st == GLS_OK; k++) {
            const double u = grid_u(i - di) + di * U_STEP * k / DIAG_SUBSTEPS;
            st = grid_measure(u, u, y, &pt);
        }
        if (st != GLS_OK)
            return;
        grid_store(g, i * N_U + i, &pt, y);
    }
}

/* Column i1 of the 2D table: from its diagonal state outward in u2, up
 * and down, each grid point continuing from the last, until the
 * oscillation dies. */
static void grid_column(grid_job *g, int i1)
{
    if (isnan(g->f[i1 * N_U + i1]))
        return;
    const double u1 = grid_u(i1);
    for (int dir = 1; dir >= -1; dir -= 2) {
        double y[GLS_STATE_DIM];
        memcpy(y, g->y[i1 * N_U + i1], sizeof y);
        for (int i2 = i1 + dir; i2 >= 0 && i2 < N_U; i2 += dir) {
            gls_similarity_point pt;
            const gls_status st =
                grid_continue(u1, grid_u(i2 - dir), u1, grid_u(i2), y, &pt);
            g->tried[i1 * N_U + i2] = 1;
            if (st != GLS_OK)
                break;
            grid_store(g, i1 * N_U + i2, &pt, y);
        }
    }
}

/* The next round of the flood: every point not tried with a tabulated
 * neighbour (the first of u1 - 1, u1 + 1, u2 - 1, u2 + 1), into the
 * front. Returns its size. */
static int grid_front(grid_job *g)
{
    g->n_front = 0;
    for (int c = 0; c < N_GRID; c++) {
        if (g->tried[c])
            continue;
        const int i1 = c / N_U, i2 = c % N_U;
        const int nb[4][2] = {{i1 - 1, i2}, {i1 + 1, i2}, {i1, i2 - 1}, {i1, i2 + 1}};
        for (int k = 0; k < 4; k++) {
            const int n1 = nb[k][0], n2 = nb[k][1];
            if (n1 < 0 || n1 >= N_U || n2 < 0 || n2 >= N_U ||
                isnan(g->f[n1 * N_U + n2]))
                continue;
            g->front[g->n_front] = c;
            g->from[g->n_front++] = n1 * N_U + n2;
            break;
        }
    }
    return g->n_front;
}

/* Point j of the front, from its neighbour's state. */
static void grid_flood_point(grid_job *g, int j)
{
    const int c = g->front[j], n = g->from[j];
    memcpy(g->front_y[j], g->y[n], sizeof g->front_y[j]);
    g->front_ok[j] = grid_continue(grid_u(n / N_U), grid_u(n % N_U), grid_u(c / N_U),
                                   grid_u(c % N_U), g->front_y[j],
                                   &g->front_pt[j]) == GLS_OK;
}

/* Takes a round's results into the table; returns how many were
 * reached. */
static int grid_front_merge(grid_job *g)
{
    int reached = 0;
    for (int j = 0; j < g->n_front; j++) {
        g->tried[g->front[j]] = 1;
        if (g->front_ok[j]) {
            grid_store(g, g->front[j], &g->front_pt[j], g->front_y[j]);
            reached++;
        }
    }
    return reached;
}

/* The work in three phases, each on all threads, jobs taken in order
 * under a lock: 0 the diagonal (which seeds the columns); 1 the halves of
 * the rest sweep and the pressure sweep, then the columns, the middle (the
 * longest) first; 2 the points of one round of the flood. */
typedef struct {
    pthread_mutex_t lock;
    int next, count, phase;
    pressure_job *pj;
    rest_job *rj;
    grid_job *g;
} work;

static void run_job(work *w, int phase, int job)
{
    if (phase == 0) {
        grid_diagonal(w->g, job == 0 ? -1 : 1);
    } else if (phase == 2) {
        grid_flood_point(w->g, job);
    } else if (job < 2) {
        rest_half(w->rj, job);
    } else if (job == 2) {
        pressure_sweep(w->pj);
    } else {
        const int k = (job - 2) / 2, i1 = U_ZERO + (job % 2 ? k : -k);
        if (i1 >= 0 && i1 < N_U)
            grid_column(w->g, i1);
    }
}

static void *worker(void *arg)
{
    work *w = arg;
    for (;;) {
        pthread_mutex_lock(&w->lock);
        const int job = w->next < w->count ? w->next++ : -1;
        pthread_mutex_unlock(&w->lock);
        if (job < 0)
            return NULL;
        run_job(w, w->phase, job);
    }
}

/* Runs count jobs of phase on n_threads threads (this one among them). */
#define MAX_THREADS 8
static void run_phase(work *w, int phase, int count, int n_threads)
{
    pthread_t th[MAX_THREADS];
    w->phase = phase;
    w->next = 0;
    w->count = count;
    int started = 0;
    for (; started < n_threads - 1; started++)
        if (pthread_create(&th[started], NULL, worker, w) != 0)
            break;
    worker(w);
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
}

static void write_array(FILE *fp, const char *name, const double *v, size_t n)
{
    fprintf(fp, "static const double %s[%zu] = {\n", name, n);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, isnan(v[i]) ? "    NAN,\n" : "    %.17g,\n", v[i]);
    fprintf(fp, "};\n\n");
}

/* The lower edge's tables under their old names, then the gap's (sharing
 * the pressures, u and f0). */
static void write_tables(FILE *fp, const pressure_job *pj, const rest_rows *rt)
{
    write_array(fp, "p_pa", pj->p, N_POINTS);
    write_array(fp, "f0_hz", pj->f, N_POINTS);
    write_array(fp, "peak_m", pj->h[0], N_POINTS);
    write_array(fp, "min_m", pj->lo[0], N_POINTS);
    fprintf(fp, "static const gls_similarity_table table = {%d, p_pa, f0_hz, "
                "peak_m, min_m};\n\n", N_POINTS);
    write_array(fp, "rest_u", rt->u, rt->n);
    write_array(fp, "rest_f0_hz", rt->f, rt->n);
    write_array(fp, "rest_peak", rt->k[0], rt->n);
    write_array(fp, "rest_min", rt->mn[0], rt->n);
    write_array(fp, "rest_oq", rt->oq[0], rt->n);
    fprintf(fp, "static const gls_similarity_rest_table rest = {%zu, rest_u, "
                "rest_f0_hz, rest_peak, rest_min, rest_oq};\n\n", rt->n);
    write_array(fp, "gap_peak_m", pj->h[1], N_POINTS);
    write_array(fp, "gap_min_m", pj->lo[1], N_POINTS);
    fprintf(fp, "static const gls_similarity_table gap_table = {%d, p_pa, f0_hz, "
                "gap_peak_m, gap_min_m};\n\n", N_POINTS);
    write_array(fp, "gap_rest_peak", rt->k[1], rt->n);
    write_array(fp, "gap_rest_min", rt->mn[1], rt->n);
    write_array(fp, "gap_rest_oq", rt->oq[1], rt->n);
    fprintf(fp, "static const gls_similarity_rest_table gap_rest = {%zu, rest_u, "
                "rest_f0_hz, gap_rest_peak, gap_rest_min, gap_rest_oq};\n\n", rt->n);
}

static void write_grid(FILE *fp, grid_job *g)
{
    for (int i = 0; i < N_U; i++)
        g->u[i] = U_SI(grid_u(i));
    write_array(fp, "rest2_u", g->u, N_U);
    write_array(fp, "rest2_f0_hz", g->f, N_GRID);
    write_array(fp, "rest2_peak", g->k, N_GRID);
    write_array(fp, "rest2_min", g->mn, N_GRID);
    write_array(fp, "rest2_oq", g->oq, N_GRID);
    fprintf(fp, "static const gls_similarity_rest2_table rest2 = {%d, %d, rest2_u, "
                "rest2_u, rest2_f0_hz, rest2_peak, rest2_min, rest2_oq};\n\n",
            N_U, N_U);
}

static const char *const accessors =
    "const gls_similarity_table *gls_similarity_builtin(void) { return &table; }\n\n"
    "const gls_similarity_rest_table *gls_similarity_rest_builtin(void)\n"
    "{\n    return &rest;\n}\n\n"
    "const gls_similarity_table *gls_similarity_builtin_obs(int observable)\n"
    "{\n    return observable == GLS_OBSERVABLE_GAP     ? &gap_table\n"
    "           : observable == GLS_OBSERVABLE_LOWER ? &table\n"
    "                                                : NULL;\n}\n\n"
    "const gls_similarity_rest_table *gls_similarity_rest_builtin_obs(int observable)\n"
    "{\n    return observable == GLS_OBSERVABLE_GAP     ? &gap_rest\n"
    "           : observable == GLS_OBSERVABLE_LOWER ? &rest\n"
    "                                                : NULL;\n}\n\n"
    "const gls_similarity_rest2_table *gls_similarity_rest2_builtin(void)\n"
    "{\n    return &rest2;\n}\n";

static int write_file(const char *path, work *w)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        perror(path);
        return 1;
    }
    fprintf(fp, "/* Generated by tools/gen_similarity.c at build time: the "
                "standard model's\n * steady states at Q = 1 (RK4, %g s step; the "
                "gap's 2D table %g s). Do not\n * edit. */\n#include <math.h>\n"
                "#include <stddef.h>\n\n#include \"glissando/similarity.h\"\n\n",
            STEP_S, GRID_STEP_S);
    write_tables(fp, w->pj, &w->rj->table);
    write_grid(fp, w->g);
    fputs(accessors, fp);
    if (fclose(fp) != 0) {
        perror(path);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gen_similarity OUT.c\n");
        return 2;
    }
    static pressure_job pj;
    static rest_job rj;
    static grid_job g;
    for (size_t i = 0; i < N_GRID; i++)
        g.f[i] = g.k[i] = g.mn[i] = g.oq[i] = NAN;
    work w = {PTHREAD_MUTEX_INITIALIZER, 0, 0, 0, &pj, &rj, &g};
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    const int n_threads = cpus < 1 ? 1 : cpus > MAX_THREADS ? MAX_THREADS : (int)cpus;
    run_phase(&w, 0, 2, n_threads);
    /* The diagonal through the origin must oscillate (a closed rest). */
    if (isnan(g.f[(U_ZERO - 1) * (N_U + 1)]) || isnan(g.f[(U_ZERO + 1) * (N_U + 1)])) {
        fprintf(stderr, "gen_similarity: the gap's diagonal does not oscillate\n");
        return 1;
    }
    run_phase(&w, 1, 3 + 2 * N_U, n_threads);
    if (pj.failed || rest_merge(&rj) != 0)
        return 1;
    for (int r = 0; r < FLOOD_ROUNDS && grid_front(&g) > 0; r++) {
        run_phase(&w, 2, g.n_front, n_threads);
        if (grid_front_merge(&g) == 0)
            break;
    }
    return write_file(argv[1], &w);
}
