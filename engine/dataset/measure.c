/*
 * measure.c — the measurement chain: band limit, relative and absolute noise, coloured noise,
 * ADC quantisation (hertz_measure.h, physics.md 12.6).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hertz_analysis.h"
#include "hertz_measure.h"
#include "hertz_sweep.h"
#include "util.h"

void hz_measure_init(hz_measure* m) {
  memset(m, 0, sizeof *m);
  m->color = HZ_NOISE_WHITE;
  m->color_lo = 1.0;
}

int hz_measure_active(const hz_measure* m) {
  return m->band || m->snr || m->noise_rms > 0 || m->bits > 0;
}

double hz_measure_sigma(const hz_measure* m, double clean_rms) {
  double sr = m->snr ? clean_rms / pow(10.0, m->snr_db / 20.0) : 0.0; /* an amplitude ratio */
  if (!(m->noise_rms > 0)) return sr;
  if (!m->snr) return m->noise_rms;
  return sqrt(m->noise_rms * m->noise_rms + sr * sr);
}

double hz_measure_step(int bits, double range) { return range / ldexp(1.0, bits); }

double hz_measure_quantize(double x, int bits, double range) {
  if (bits <= 0) return x;
  double q = hz_measure_step(bits, range), half = 0.5 * range;
  double y = q * nearbyint(x / q);
  if (y > half - q) y = half - q; /* codes -2^(b-1) .. 2^(b-1) - 1 */
  if (y < -half) y = -half;
  return y;
}

int hz_measure_check(const hz_measure* m, double fs, const char* what, hz_error* err) {
  if (m->noise_rms < 0 || !isfinite(m->noise_rms))
    return hzu_error(err, HZ_ERR_INPUT, "%s: noise rms must be >= 0, got %g", what, m->noise_rms);
  if (m->bits < 0 || m->bits > 32)
    return hzu_error(err, HZ_ERR_INPUT, "%s: ADC bits must be 1-32, got %d", what, m->bits);
  if (m->bits > 0 && !(m->range > 0 && isfinite(m->range)))
    return hzu_error(err, HZ_ERR_INPUT, "%s: ADC range must be > 0 with bits, got %g", what,
                     m->range);
  if (m->color == HZ_NOISE_PINK && !(m->color_lo > 0 && m->color_lo < 0.5 * fs))
    return hzu_error(err, HZ_ERR_INPUT,
                     "%s: pink noise needs 0 < lowest frequency %g < fs/2 = %g Hz", what,
                     m->color_lo, 0.5 * fs);
  if (m->color == HZ_NOISE_BAND &&
      !(m->color_lo >= 0 && m->color_hi > m->color_lo && m->color_lo < 0.5 * fs))
    return hzu_error(err, HZ_ERR_INPUT,
                     "%s: band noise needs 0 <= low < high (and low < fs/2), got %g-%g Hz", what,
                     m->color_lo, m->color_hi);
  return 0;
}

/* noise of sample RMS exactly sigma with the requested spectrum: white noise, band-limited to
 * [lo, hi], or pink as a staircase of octave bands each of equal power */
static int coloured(const hz_measure* m, double* w, long n, double fs, double sigma, uint64_t* g) {
  for (long i = 0; i < n; i++) w[i] = hz_rng_normal(g);
  if (m->color == HZ_NOISE_BAND) {
    if (hz_band_limit(w, n, fs, m->color_lo, m->color_hi)) return -1;
  } else {
    double* b = malloc((size_t)n * sizeof *b);
    double* acc = calloc((size_t)n, sizeof *acc);
    if (!b || !acc) return free(b), free(acc), -1;
    for (double lo = m->color_lo; lo < 0.5 * fs; lo *= 2.0) {
      memcpy(b, w, (size_t)n * sizeof *b);
      double hi = fmin(2.0 * lo, 0.5 * fs);
      if (hz_band_limit(b, n, fs, lo, hi)) return free(b), free(acc), -1;
      double gain = sqrt(m->color_lo / lo); /* 1/f power: the same power in every octave */
      for (long i = 0; i < n; i++) acc[i] += gain * b[i];
    }
    memcpy(w, acc, (size_t)n * sizeof *w);
    free(b), free(acc);
  }
  double s2 = 0;
  for (long i = 0; i < n; i++) s2 += w[i] * w[i];
  double k = s2 > 0 ? sigma / sqrt(s2 / (double)n) : 0.0;
  for (long i = 0; i < n; i++) w[i] *= k;
  return 0;
}

int hz_measure_apply(const hz_measure* m, double* x, long n, double fs, uint64_t seed,
                     hz_error* err) {
  if (hz_measure_check(m, fs, "measurement", err)) return 1;
  if (m->band && hz_band_limit(x, n, fs, m->band_lo, m->band_hi))
    return hzu_error(err, HZ_ERR_MEMORY, "measurement: band limit: out of memory");
  if (m->snr || m->noise_rms > 0) {
    double rms = 0.0;
    if (m->snr) {
      hz_signal_stats st;
      hz_signal_statistics(x, n, &st);
      rms = st.rms;
    }
    double sigma = hz_measure_sigma(m, rms);
    uint64_t g = seed;
    if (m->color == HZ_NOISE_WHITE) {
      for (long i = 0; i < n; i++) x[i] += sigma * hz_rng_normal(&g);
    } else {
      double* w = malloc((size_t)(n > 0 ? n : 1) * sizeof *w);
      if (!w || coloured(m, w, n, fs, sigma, &g)) {
        free(w);
        return hzu_error(err, HZ_ERR_MEMORY, "measurement: coloured noise: out of memory");
      }
      for (long i = 0; i < n; i++) x[i] += w[i];
      free(w);
    }
  }
  if (m->bits > 0)
    for (long i = 0; i < n; i++) x[i] = hz_measure_quantize(x[i], m->bits, m->range);
  return 0;
}

int hz_measure_stream_init(hz_measure_stream* s, const hz_measure* m, const hz_model* model,
                           const int* apply, uint64_t seed, hz_sample_fn next, void* next_user,
                           hz_error* err) {
  memset(s, 0, sizeof *s);
  if (m->band || m->snr || m->color != HZ_NOISE_WHITE)
    return hzu_error(err, HZ_ERR_INPUT,
                     "measurement while running: only white noise of a given rms and the ADC");
  if (hz_measure_check(m, 1.0, "measurement", err)) return 1;
  int n = model->nchan;
  s->m = *m;
  s->nchan = n;
  s->apply = calloc((size_t)(n ? n : 1), sizeof *s->apply);
  s->gen = calloc((size_t)(n ? n : 1), sizeof *s->gen);
  s->buf = calloc((size_t)(n ? n : 1), sizeof *s->buf);
  if (!s->apply || !s->gen || !s->buf) {
    hz_measure_stream_free(s);
    return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  }
  for (int k = 0; k < n; k++) {
    s->apply[k] = apply ? apply[k] : 1;
    s->gen[k] = hz_rng_seed(seed, model->chan_name[k], 0); /* as a sweep's case 0 */
  }
  s->next = next;
  s->next_user = next_user;
  return 0;
}

int hz_measure_stream_sample(void* user, double t, const double* chan, int nchan) {
  hz_measure_stream* s = user;
  for (int k = 0; k < nchan && k < s->nchan; k++) {
    double x = chan[k];
    if (s->apply[k]) {
      if (s->m.noise_rms > 0) x += s->m.noise_rms * hz_rng_normal(&s->gen[k]);
      if (s->m.bits > 0) x = hz_measure_quantize(x, s->m.bits, s->m.range);
    }
    s->buf[k] = x;
  }
  return s->next(s->next_user, t, s->buf, nchan);
}

void hz_measure_stream_free(hz_measure_stream* s) {
  free(s->apply);
  free(s->gen);
  free(s->buf);
  memset(s, 0, sizeof *s);
}

void hz_sweep_measure(const hz_sweep* s, hz_measure* m) {
  hz_measure_init(m);
  m->band = s->band, m->band_lo = s->band_lo, m->band_hi = s->band_hi;
  m->snr = s->noise, m->snr_db = s->snr_db;
  m->noise_rms = s->noise_rms;
  m->color = (hz_noise_color)s->noise_color;
  if (s->noise_color) m->color_lo = s->noise_lo, m->color_hi = s->noise_hi;
  m->bits = s->adc_bits, m->range = s->adc_range;
}

double hz_measure_model_noise(const hz_model* m) {
  for (int i = 0; i < m->nparam; i++)
    if (m->param[i].type == HZ_PARAM_NUMBER && strcmp(m->param[i].name, "noise_rms") == 0) {
      double v = strtod(m->param[i].value, NULL);
      return v > 0 && isfinite(v) ? v : 0.0;
    }
  return 0.0;
}
