/* rise_c [SCENE.json [STEPS]]: runs a scene (default "{}", the party balloon) for STEPS steps
 * through libballoon_c and prints the state, one `key value` per line. */
#include <balloon/balloon.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  balloon_sim* sim = NULL;
  balloon_status s = argc > 1 ? balloon_sim_create_file(argv[1], &sim) : balloon_sim_create_json("{}", &sim);
  if (s == BALLOON_OK) s = balloon_sim_step(sim, argc > 2 ? atoi(argv[2]) : 100);
  balloon_diagnostics d;
  if (s == BALLOON_OK) s = balloon_sim_diagnostics(sim, &d);
  if (s != BALLOON_OK) {
    fprintf(stderr, "rise_c: %s: %s\n", balloon_status_name(s), balloon_last_error());
    balloon_sim_destroy(sim);
    return 2;
  }
  const size_t n = balloon_sim_vertex_count(sim);
  double* xyz = malloc(3 * n * sizeof *xyz);
  if (!xyz) {
    fprintf(stderr, "rise_c: out of memory\n");
    balloon_sim_destroy(sim);
    return 2;
  }
  s = balloon_sim_positions(sim, xyz, 3 * n);
  double top = -1e300;
  for (size_t i = 0; s == BALLOON_OK && i < n; ++i)
    if (xyz[3 * i + 2] > top) top = xyz[3 * i + 2];
  printf("version %s\nvertices %zu\nsteps %lld\n", balloon_version(), n, (long long)d.steps);
  printf("t %.9g\nvolume %.9g\ngauge %.9g\ncz %.9g\npopped %d\ntop %.9g\n", d.time, d.volume, d.gauge,
         d.centroid[2], d.popped, top);
  free(xyz);
  balloon_sim_destroy(sim);
  return s == BALLOON_OK ? 0 : 2;
}
