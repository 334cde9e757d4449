/*
 * h5_writer.c — signals and labels as HDF5 (see hertz_io.h).  h5py reads them as
 * f["sensor"][:] and f.attrs["fault"].
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "hertz_io.h"
#include "util.h"

static pthread_mutex_t h5_lock = PTHREAD_MUTEX_INITIALIZER;

static int attr_text(hid_t obj, const char* key, const char* v) {
  /* variable-length UTF-8: h5py reads these as str */
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, key, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  int rc = a < 0 || H5Awrite(a, t, &v) < 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  return rc;
}

static int attr_num(hid_t obj, const char* key, double v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, key, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  int rc = a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  return rc;
}

static int dataset(hid_t file, hid_t dcpl, const char* name, const char* unit, long n, const double* x,
                   long stride) {
  hsize_t dims[1] = {(hsize_t)n};
  hid_t sp = H5Screate_simple(1, dims, NULL);
  hid_t d = H5Dcreate2(file, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  int rc = d < 0;
  if (!rc) {
    double* col = malloc((size_t)(n ? n : 1) * sizeof *col);
    for (long i = 0; i < n && col; i++) col[i] = x[i * stride];
    rc = !col || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, col) < 0;
    free(col);
    if (!rc && unit) rc = attr_text(d, "unit", unit);
    H5Dclose(d);
  }
  H5Sclose(sp);
  return rc;
}

int hz_h5_write(const char* path, int nchan, const char* const* names, const char* const* units,
                long n, const double* t, const double* data, const hz_attr* attrs, int nattr,
                hz_error* err) {
  char* tmp = hz_temp_name(path);
  if (!tmp) return hzu_error(err, HZ_ERR_MEMORY, "out of memory");
  pthread_mutex_lock(&h5_lock);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors come back as values, not prints */
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE), dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(fcpl, 0); /* no timestamps: identical content, identical bytes */
  H5Pset_obj_track_times(dcpl, 0);
  hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  int rc = f < 0;
  /* what failed, for the message: a name written twice is the usual cause */
  const char* what = "the file";
  const char* name = "";
  if (!rc) rc = dataset(f, dcpl, "t", "s", n, t, 1), what = "dataset ", name = "t";
  for (int c = 0; c < nchan && !rc; c++)
    rc = dataset(f, dcpl, names[c], units ? units[c] : NULL, n, data + c, nchan), name = names[c];
  for (int a = 0; a < nattr && !rc; a++) {
    for (int b = 0; b < a && !rc; b++) rc = strcmp(attrs[a].key, attrs[b].key) == 0;
    if (!rc)
      rc = attrs[a].text ? attr_text(f, attrs[a].key, attrs[a].text)
                         : attr_num(f, attrs[a].key, attrs[a].num);
    what = "attribute ", name = attrs[a].key;
  }
  if (f >= 0 && H5Fclose(f) < 0 && !rc) rc = 1, what = "the file", name = "";
  H5Pclose(fcpl);
  H5Pclose(dcpl);
  pthread_mutex_unlock(&h5_lock);
  if (!rc && rename(tmp, path)) rc = 1, what = "the file (rename)", name = "";
  if (rc) {
    unlink(tmp);
    hzu_error(err, HZ_ERR_IO, "%s: writing HDF5 failed at %s%s%s%s", path, what, *name ? "'" : "",
              name, *name ? "'" : "");
  }
  free(tmp);
  return rc ? HZ_ERR_IO : 0;
}
