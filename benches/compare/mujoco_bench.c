// MuJoCo (C API) timings of the planar 6-DOF iCub, for benches/compare/run.sh.
//
// Loads the MJCF that `compare-export` generated from our parameters
// (model.xml: hinges about +-y, pinned stance ankle, gravity, contacts,
// constraints and limits disabled, 1 ms step), checks mj_fullM and qacc
// against our M(q) and forward dynamics at the state of check.txt, then times
// on the 256 states of states.txt (the ones our criterion benches use):
//   mj_forward          (the whole forward pipeline at a state; ~ our forward_dynamics)
//   mj_step_euler       (one 1 ms step, mjINT_EULER; ~ our step_euler_1ms)
//   mj_step_rk4         (one 1 ms step, mjINT_RK4;   ~ our step_rk4_1ms)
// Each call starts from state k (qpos, qvel, qfrc_applied copied in, time 0),
// cycling through the states. Prints `<name> <median ns> <min ns>` over 31
// batches (medians of batch means).
//
// usage: mujoco_bench DIR

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

static double *read_numbers(const char *path, int *count) {
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "cannot read %s\n", path);
    exit(2);
  }
  int cap = 1024, n = 0;
  double *v = malloc(cap * sizeof(double)), x;
  while (fscanf(f, "%lf", &x) == 1) {
    if (n == cap) v = realloc(v, (cap *= 2) * sizeof(double));
    v[n++] = x;
  }
  fclose(f);
  *count = n;
  return v;
}

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static const mjModel *M;
static mjData *D;
static double *S;

static void load_state(int k) {
  const double *s = S + 18 * (k & 255);
  D->time = 0;
  memcpy(D->qpos, s, 6 * sizeof(double));
  memcpy(D->qvel, s + 6, 6 * sizeof(double));
  memcpy(D->qfrc_applied, s + 12, 6 * sizeof(double));
}

static void op_forward(int k) {
  load_state(k);
  mj_forward(M, D);
}
static void op_step(int k) {
  load_state(k);
  mj_step(M, D);
}

static void time_it(const char *name, void (*f)(int), int n) {
  enum { BATCHES = 31 };
  double per[BATCHES];
  for (int i = 0; i < n / 4; ++i) f(i);
  for (int b = 0; b < BATCHES; ++b) {
    double t0 = now_ns();
    for (int i = 0; i < n; ++i) f(i);
    per[b] = (now_ns() - t0) / n;
  }
  qsort(per, BATCHES, sizeof(double), cmp);
  printf("%s %.2f %.2f\n", name, per[BATCHES / 2], per[0]);
  fflush(stdout);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: mujoco_bench DIR\n");
    return 2;
  }
  char path[4096], err[1000] = "";
  snprintf(path, sizeof path, "%s/model.xml", argv[1]);
  mjModel *m = mj_loadXML(path, NULL, err, sizeof err);
  if (!m) {
    fprintf(stderr, "mj_loadXML: %s\n", err);
    return 1;
  }
  M = m;
  D = mj_makeData(m);
  if (m->nv != 6) {
    fprintf(stderr, "expected 6 dofs, got %d\n", (int)m->nv);
    return 1;
  }

  int nc;
  snprintf(path, sizeof path, "%s/check.txt", argv[1]);
  double *c = read_numbers(path, &nc);
  memcpy(D->qpos, c, 6 * sizeof(double));
  memcpy(D->qvel, c + 6, 6 * sizeof(double));
  memcpy(D->qfrc_applied, c + 12, 6 * sizeof(double));
  mj_forward(m, D);
  double full[36], dm = 0, da = 0;
  mj_fullM(m, D, full);
  for (int i = 0; i < 36; ++i) dm = fmax(dm, fabs(full[i] - c[18 + i]));
  for (int i = 0; i < 6; ++i) da = fmax(da, fabs(D->qacc[i] - c[54 + i]));
  printf("check max|M_mj - M_ours| %.3e max|qacc - fd_ours| %.3e (MuJoCo %s)\n", dm, da, mj_versionString());
  if (!(dm < 1e-9 && da < 1e-7)) {
    fprintf(stderr, "MuJoCo model disagrees with ours\n");
    return 1;
  }

  int ns;
  snprintf(path, sizeof path, "%s/states.txt", argv[1]);
  S = read_numbers(path, &ns);
  if (ns != 256 * 18) {
    fprintf(stderr, "states.txt: expected 256 states\n");
    return 1;
  }
  time_it("mj_forward", op_forward, 100000);
  m->opt.integrator = mjINT_EULER;
  time_it("mj_step_euler", op_step, 100000);
  m->opt.integrator = mjINT_RK4;
  time_it("mj_step_rk4", op_step, 50000);
  mj_deleteData(D);
  mj_deleteModel(m);
  return 0;
}
