/*
 * embed.c — hertz inside another program: load a model, run it, read one channel through the
 * public API.  Prints "t,<channel>" as CSV, the same numbers `hertz run` writes.
 *
 *   cc embed.c $(pkg-config --cflags --libs hertz) -o embed
 *   ./embed models/examples/two_mass.lua x2 k=2e4 > x2.csv
 */
#include <stdio.h>
#include <string.h>

#include <hertz.h>

typedef struct reader {
  int channel;
  long samples;
} reader;

static int on_sample(void* user, double t, const double* chan, int nchan) {
  reader* r = user;
  (void)nchan;
  printf("%.17g,%.17g\n", t, chan[r->channel]);
  r->samples++;
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s MODEL.lua CHANNEL [NAME=VALUE]...\n", argv[0]);
    return 1;
  }
  hz_override sets[64];
  int nset = 0;
  for (int i = 3; i < argc && nset < 64; i++) {
    char* eq = strchr(argv[i], '=');
    if (!eq) continue;
    *eq = 0;
    sets[nset++] = (hz_override){argv[i], eq + 1};
  }
  hz_error err = {0};
  hz_spec* spec = hz_load_lua(argv[1], sets, nset, &err); /* tier 1: the mutable spec */
  hz_model* m = spec ? hz_compile(spec, &err) : NULL;      /* tier 2: the immutable model */
  hz_spec_free(spec);
  hz_data* d = m ? hz_data_new(m, &err) : NULL;            /* tier 3: one run's data */
  if (!d) {
    fprintf(stderr, "embed: %s\n", err.msg);
    hz_model_free(m);
    return 1;
  }
  reader r = {-1, 0};
  for (int k = 0; k < m->nchan; k++)
    if (strcmp(m->chan_name[k], argv[2]) == 0) r.channel = k;
  if (r.channel < 0) {
    fprintf(stderr, "embed: %s has no channel %s\n", m->name, argv[2]);
    return 1;
  }
  hz_options o;
  hz_options_default(&o, m); /* the model's simulation{} defaults, CVODE + KLU, rtol 1e-6 */
  printf("t,%s\n", argv[2]);
  int rc = hz_run(m, d, &o, on_sample, &r, &err);
  if (rc) fprintf(stderr, "embed: %s\n", err.msg);
  else fprintf(stderr, "embed: %ld samples, %ld steps\n", r.samples, hz_data_stats(d)->steps);
  hz_data_free(d);
  hz_model_free(m);
  return rc ? 1 : 0;
}
