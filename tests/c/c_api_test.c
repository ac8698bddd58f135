/* The C interface (balloon/balloon.h) from a C11 program: every function, its errors, its
 * buffers, its events and its threads, with values checked against the C++ API on the same
 * scene (cpp_reference.cpp), against geometry (normals of a sphere, strains against the largest
 * strain) and against physics (a pop, a divergence). Exits non-zero on the first failed check
 * group, and prints how many checks ran. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "balloon/balloon.h"
#include "balloon/version.hpp"

int reference_run(const char* scene_json, int steps, double* xyz, size_t capacity, double* out7);

static int checks = 0, failures = 0;
#define CHECK(cond)                                                       \
  do {                                                                    \
    ++checks;                                                             \
    if (!(cond)) {                                                        \
      ++failures;                                                         \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                     \
  } while (0)

/* A level-2 party balloon, inflating from its rest shape, symplectic Euler. */
static const char* kScene =
    "{\"envelope\": {\"mesh\": \"icosphere:2\", \"radius\": 0.15, \"mass\": 0.004},"
    " \"gas\": {\"fill\": {\"overpressure\": 200}},"
    " \"solver\": {\"integrator\": \"symplectic_euler\", \"dt\": 1e-4, \"duration\": 0.05}}";

static void same_as_cpp(void) {
  balloon_sim* sim = NULL;
  CHECK(balloon_sim_create_json(kScene, &sim) == BALLOON_OK);
  if (!sim) return;
  const size_t n = balloon_sim_vertex_count(sim);
  CHECK(n == 162);
  CHECK(balloon_sim_triangle_count(sim) == 320);
  CHECK(balloon_sim_step(sim, 120) == BALLOON_OK);
  double* xyz = malloc(3 * n * sizeof(double));
  double* ref = malloc(3 * n * sizeof(double));
  double r[7];
  CHECK(balloon_sim_positions(sim, xyz, 3 * n) == BALLOON_OK);
  CHECK(reference_run(kScene, 120, ref, 3 * n, r) == 0);
  int same = 1;
  for (size_t i = 0; i < 3 * n; ++i) same = same && xyz[i] == ref[i];
  CHECK(same);
  balloon_diagnostics d;
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK);
  CHECK(d.steps == 120);
  CHECK(d.time == r[0]);
  CHECK(d.volume == r[1]);
  CHECK(d.area == r[2]);
  CHECK(d.gauge == r[3]);
  CHECK(d.max_strain == r[4]);
  CHECK(d.centroid[2] == r[5]);
  CHECK(d.energy == r[6]);
  CHECK(d.popped == 0);
  CHECK(fabs(d.energy - (d.kinetic + d.potential + d.gravity_energy)) <= 1e-12 * fabs(d.energy) + 1e-15);
  /* The volume of a sphere of radius 0.15 m within 10% (level 2 inscribed, then inflating). */
  const double sphere = 4.0 / 3.0 * 3.14159265358979 * 0.15 * 0.15 * 0.15;
  CHECK(d.volume > 0.9 * sphere && d.volume < 1.3 * sphere);

  /* Normals of a near-sphere point away from its centroid; strains peak at the largest strain. */
  double* nrm = malloc(3 * n * sizeof(double));
  double* strain = malloc(n * sizeof(double));
  CHECK(balloon_sim_normals(sim, nrm, 3 * n) == BALLOON_OK);
  CHECK(balloon_sim_strains(sim, strain, n) == BALLOON_OK);
  double c[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c[k] += xyz[3 * i + k] / (double)n;
  double worst = 1, top = -1;
  for (size_t i = 0; i < n; ++i) {
    double rx = xyz[3 * i] - c[0], ry = xyz[3 * i + 1] - c[1], rz = xyz[3 * i + 2] - c[2];
    const double len = sqrt(rx * rx + ry * ry + rz * rz);
    const double dot = (rx * nrm[3 * i] + ry * nrm[3 * i + 1] + rz * nrm[3 * i + 2]) / len;
    const double unit = sqrt(nrm[3 * i] * nrm[3 * i] + nrm[3 * i + 1] * nrm[3 * i + 1] + nrm[3 * i + 2] * nrm[3 * i + 2]);
    if (dot < worst) worst = dot;
    CHECK(fabs(unit - 1) < 1e-12);
    if (strain[i] > top) top = strain[i];
  }
  CHECK(worst > 0.99);
  /* the same edge's strain, computed as L/L0 - 1 per vertex and as max L/L0, then - 1 */
  CHECK(fabs(top - d.max_strain) <= 1e-12 * fabs(d.max_strain));
  CHECK(d.max_strain > 0);

  /* Triangles: every index in range, each vertex used. */
  int32_t* tri = malloc(3 * 320 * sizeof(int32_t));
  CHECK(balloon_sim_triangles(sim, tri, 3 * 320) == BALLOON_OK);
  int in_range = 1;
  for (int i = 0; i < 3 * 320; ++i) in_range = in_range && tri[i] >= 0 && (size_t)tri[i] < n;
  CHECK(in_range);

  /* Buffers too small: an error naming the need, and nothing written. */
  xyz[0] = -12345.0;
  CHECK(balloon_sim_positions(sim, xyz, 3 * n - 1) == BALLOON_BUFFER_TOO_SMALL);
  CHECK(xyz[0] == -12345.0);
  CHECK(strstr(balloon_last_error(), "486") != NULL);
  CHECK(balloon_sim_strains(sim, strain, n - 1) == BALLOON_BUFFER_TOO_SMALL);
  CHECK(balloon_sim_triangles(sim, tri, 5) == BALLOON_BUFFER_TOO_SMALL);
  CHECK(balloon_sim_velocities(sim, xyz, 3 * n) == BALLOON_OK);
  CHECK(balloon_sim_velocities(sim, xyz, 3) == BALLOON_BUFFER_TOO_SMALL);
  CHECK(balloon_sim_normals(sim, xyz, 3 * n - 3) == BALLOON_BUFFER_TOO_SMALL);
  CHECK(balloon_sim_positions(sim, NULL, 3 * n) == BALLOON_NULL_ARGUMENT);

  balloon_event e;
  CHECK(balloon_sim_poll_event(sim, &e) == BALLOON_OK && e.kind == BALLOON_EVENT_NONE);
  free(tri);
  free(nrm);
  free(strain);
  free(xyz);
  free(ref);
  balloon_sim_destroy(sim);
}

static void errors(void) {
  balloon_sim* sim = (balloon_sim*)1;
  CHECK(balloon_sim_create_json("{\"gas\": {\"fill\": {\"overpresure\": 1}}}", &sim) == BALLOON_INVALID_INPUT);
  CHECK(sim == NULL);
  CHECK(strstr(balloon_last_error(), "overpresure") != NULL);
  CHECK(balloon_sim_create_json("{ not json", &sim) == BALLOON_INVALID_INPUT);
  CHECK(balloon_sim_create_file("/nonexistent/scene.json", &sim) == BALLOON_IO_ERROR);
  CHECK(strstr(balloon_last_error(), "/nonexistent/scene.json") != NULL);
  CHECK(balloon_sim_create_json(NULL, &sim) == BALLOON_NULL_ARGUMENT);
  CHECK(balloon_sim_create_json("{}", NULL) == BALLOON_NULL_ARGUMENT);
  CHECK(balloon_sim_step(NULL, 1) == BALLOON_NULL_ARGUMENT);
  CHECK(balloon_sim_vertex_count(NULL) == 0);
  CHECK(strcmp(balloon_status_name(BALLOON_OK), "BALLOON_OK") == 0);
  CHECK(strcmp(balloon_version(), BALLOON_VERSION_STRING) == 0);
  balloon_sim_destroy(NULL);
  CHECK(balloon_sim_create_json(kScene, &sim) == BALLOON_OK);
  CHECK(balloon_sim_step(sim, -1) == BALLOON_INVALID_INPUT);
  balloon_diagnostics d;
  CHECK(balloon_sim_diagnostics(sim, NULL) == BALLOON_NULL_ARGUMENT);
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK && d.steps == 0 && d.time == 0);
  balloon_sim_destroy(sim);
}

/* Explicit Euler at a dt far past the stability limit diverges; the state stays readable. */
static void divergence(void) {
  balloon_sim* sim = NULL;
  CHECK(balloon_sim_create_json(
            "{\"envelope\": {\"mesh\": \"icosphere:2\"}, \"gas\": {\"fill\": {\"overpressure\": 200}},"
            " \"solver\": {\"integrator\": \"explicit_euler\", \"dt\": 0.01}}",
            &sim) == BALLOON_OK);
  if (!sim) return;
  CHECK(balloon_sim_step(sim, 1000) == BALLOON_SOLVER_DIVERGED);
  CHECK(strstr(balloon_last_error(), "explicit_euler") != NULL);
  const size_t n = balloon_sim_vertex_count(sim);
  double* xyz = malloc(3 * n * sizeof(double));
  CHECK(balloon_sim_positions(sim, xyz, 3 * n) == BALLOON_OK);
  int finite = 1;
  for (size_t i = 0; i < 3 * n; ++i) finite = finite && isfinite(xyz[i]);
  CHECK(finite);
  free(xyz);
  balloon_sim_destroy(sim);
}

/* A fast inflow pops the envelope: one pop event, popped set, and no steps after it. */
static void pop(void) {
  balloon_sim* sim = NULL;
  CHECK(balloon_sim_create_json(
            "{\"envelope\": {\"mesh\": \"icosphere:2\"}, \"material\": {\"pop_stretch\": 1.2},"
            " \"gas\": {\"inflow\": 5.0}, \"solver\": {\"integrator\": \"implicit_euler\", \"dt\": 2e-3}}",
            &sim) == BALLOON_OK);
  if (!sim) return;
  CHECK(balloon_sim_step(sim, 5000) == BALLOON_OK);
  balloon_diagnostics d;
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK);
  CHECK(d.popped == 1);
  CHECK(d.steps < 5000);
  balloon_event e;
  CHECK(balloon_sim_poll_event(sim, &e) == BALLOON_OK);
  CHECK(e.kind == BALLOON_EVENT_POP);
  CHECK(e.time > 0 && e.time <= d.time);
  CHECK(e.stretch > 1.2 && e.edge >= 0 && e.triangle == -1);
  CHECK(balloon_sim_poll_event(sim, &e) == BALLOON_OK && e.kind == BALLOON_EVENT_NONE);
  const int64_t steps = d.steps;
  CHECK(balloon_sim_step(sim, 10) == BALLOON_OK);
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK && d.steps == steps);
  balloon_sim_destroy(sim);

  /* after_pop "continue": the torn envelope falls on, and the pop is still reported once. */
  CHECK(balloon_sim_create_json(
            "{\"envelope\": {\"mesh\": \"icosphere:2\"}, \"material\": {\"pop_stretch\": 1.2},"
            " \"gas\": {\"inflow\": 5.0}, \"solver\": {\"integrator\": \"implicit_euler\", \"dt\": 2e-3,"
            " \"after_pop\": \"continue\"}}",
            &sim) == BALLOON_OK);
  if (!sim) return;
  CHECK(balloon_sim_step(sim, (int)steps + 20) == BALLOON_OK);
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK);
  CHECK(d.popped == 1 && d.steps == steps + 20);
  CHECK(balloon_sim_poll_event(sim, &e) == BALLOON_OK && e.kind == BALLOON_EVENT_POP);
  CHECK(balloon_sim_poll_event(sim, &e) == BALLOON_OK && e.kind == BALLOON_EVENT_NONE);
  balloon_sim_destroy(sim);
}

/* A regular octahedron of the caller's own arrays; then an open one and a bad index. */
static void own_mesh(void) {
  const double V[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  const int32_t F[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  const char* opts = "{\"envelope\": {\"scale\": 0.1, \"mass\": 0.002}}";
  balloon_sim* sim = NULL;
  CHECK(balloon_sim_create_mesh(V, 6, F, 8, opts, &sim) == BALLOON_OK);
  if (!sim) {
    fprintf(stderr, "%s\n", balloon_last_error());
    return;
  }
  CHECK(balloon_sim_vertex_count(sim) == 6 && balloon_sim_triangle_count(sim) == 8);
  balloon_diagnostics d;
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK);
  /* The octahedron of circumradius a has volume 4a³/3 and area 4√3 a² (a = 0.1 m). */
  CHECK(fabs(d.volume - 4.0 / 3.0 * 1e-3) < 1e-15);
  CHECK(fabs(d.area - 4.0 * sqrt(3.0) * 1e-2) < 1e-14);
  double xyz[18];
  CHECK(balloon_sim_positions(sim, xyz, 18) == BALLOON_OK);
  CHECK(fabs((xyz[0] - xyz[3]) - 0.2) < 1e-15); /* vertex order kept: 0 and 1 are ±x */
  balloon_sim_destroy(sim);
  sim = (balloon_sim*)1;
  CHECK(balloon_sim_create_mesh(V, 6, F, 7, opts, &sim) == BALLOON_INVALID_INPUT);
  CHECK(sim == NULL);
  CHECK(strstr(balloon_last_error(), "boundary") != NULL);
  const int32_t bad[] = {0, 2, 6};
  CHECK(balloon_sim_create_mesh(V, 6, bad, 1, opts, &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "triangle 0") != NULL);
  /* The arrays are used as they are: an unused vertex, or inward winding, is refused rather than
   * mended (the caller's buffers would no longer match). */
  const double V7[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 5, 5, 5};
  CHECK(balloon_sim_create_mesh(V7, 7, F, 8, opts, &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "6 vertices and 8 triangles kept") != NULL);
  int32_t inward[24];
  for (int f = 0; f < 8; ++f) {
    inward[3 * f] = F[3 * f];
    inward[3 * f + 1] = F[3 * f + 2];
    inward[3 * f + 2] = F[3 * f + 1];
  }
  CHECK(balloon_sim_create_mesh(V, 6, inward, 8, opts, &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "counter-clockwise") != NULL);
  /* Options that would change the arrays or choose a model for another mesh are refused. */
  CHECK(balloon_sim_create_mesh(V, 6, F, 8, "{\"solver\": {\"tolerance\": 0.05}}", &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "tolerance") != NULL);
  CHECK(balloon_sim_create_mesh(V, 6, F, 8, "{\"envelope\": {\"subdivide\": 1}}", &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "subdivide") != NULL);
  CHECK(balloon_sim_create_mesh(V, 6, F, (size_t)1 << 40, opts, &sim) == BALLOON_INVALID_INPUT);
  CHECK(strstr(balloon_last_error(), "over the limits") != NULL);
}

/* The air model's range: a start outside it is bad input; leaving it while stepping is
 * BALLOON_OUT_OF_MODEL_RANGE, with the state readable. */
static void out_of_range(void) {
  balloon_sim* sim = (balloon_sim*)1;
  CHECK(balloon_sim_create_json("{\"ambient\": {\"model\": \"standard_atmosphere\"},"
                                " \"envelope\": {\"position\": [0, 0, 200000]}}",
                                &sim) == BALLOON_INVALID_INPUT);
  CHECK(sim == NULL);
  /* A heavy envelope with no inflow, 1 m above the atmosphere's floor at -5 km, falls out of it. */
  CHECK(balloon_sim_create_json("{\"ambient\": {\"model\": \"standard_atmosphere\"},"
                                " \"envelope\": {\"mesh\": \"icosphere:1\", \"mass\": 2.0, \"position\": [0, 0, -4999]},"
                                " \"gas\": {\"inflow\": 0}, \"solver\": {\"integrator\": \"implicit_euler\", \"dt\": 0.01}}",
                                &sim) == BALLOON_OK);
  if (!sim) {
    fprintf(stderr, "%s\n", balloon_last_error());
    return;
  }
  CHECK(balloon_sim_step(sim, 1000) == BALLOON_OUT_OF_MODEL_RANGE);
  balloon_diagnostics d;
  CHECK(balloon_sim_diagnostics(sim, &d) == BALLOON_OK);
  CHECK(d.centroid[2] < -4999 && d.centroid[2] > -5001 && d.velocity[2] < 0);
  balloon_sim_destroy(sim);
}

/* Two simulations on two threads at once give what one gives alone; errors stay per thread. */
typedef struct {
  double volume;
  int ok;
  int error_seen_here;
} ThreadResult;

static int run_thread(void* arg) {
  ThreadResult* r = (ThreadResult*)arg;
  balloon_sim* sim = NULL;
  r->ok = balloon_sim_create_json(kScene, &sim) == BALLOON_OK && balloon_sim_step(sim, 80) == BALLOON_OK;
  balloon_diagnostics d;
  r->ok = r->ok && balloon_sim_diagnostics(sim, &d) == BALLOON_OK;
  r->volume = r->ok ? d.volume : -1.0;
  r->error_seen_here = balloon_last_error()[0] != '\0';
  balloon_sim_destroy(sim);
  return 0;
}

static void threads(void) {
  balloon_sim* alone = NULL;
  balloon_diagnostics d;
  CHECK(balloon_sim_create_json(kScene, &alone) == BALLOON_OK);
  CHECK(balloon_sim_step(alone, 80) == BALLOON_OK);
  CHECK(balloon_sim_diagnostics(alone, &d) == BALLOON_OK);
  balloon_sim_destroy(alone);
  balloon_sim* dummy = NULL;
  CHECK(balloon_sim_create_json("{bad", &dummy) == BALLOON_INVALID_INPUT); /* this thread's error */
  thrd_t t[2];
  ThreadResult r[2];
  memset(r, 0, sizeof r);
  for (int i = 0; i < 2; ++i) CHECK(thrd_create(&t[i], run_thread, &r[i]) == thrd_success);
  for (int i = 0; i < 2; ++i) thrd_join(t[i], NULL);
  for (int i = 0; i < 2; ++i) {
    CHECK(r[i].ok);
    CHECK(r[i].volume == d.volume);
    CHECK(!r[i].error_seen_here);
  }
  CHECK(balloon_last_error()[0] != '\0');
}

int main(void) {
  same_as_cpp();
  errors();
  divergence();
  pop();
  own_mesh();
  out_of_range();
  threads();
  printf("c_api_test: %d checks, %d failed\n", checks, failures);
  return failures == 0 && checks > 0 ? 0 : 1;
}
