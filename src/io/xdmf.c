/* crossdyn: XDMF 2 sidecars for ParaView (docs/output.md, "ParaView").
 *
 * The sidecar is made from the committed HDF5 file itself: every known
 * group with fields over x becomes one grid (n_x points at (x, 0, 0), a
 * Polyvertex: ParaView 5.11's XDMF 2 reader misreads the y and z axes of a
 * VXVYVZ rectilinear mesh); its float datasets of the grid's shape become
 * point arrays. Time-like axes become a temporal collection with one child
 * grid per time value, reading one row of the datasets each (HyperSlab), so
 * ParaView's time steps are the file's t_field, t, cycle or tonnage values
 * (the probes: n_p points over /pass/t). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "core/partial_impl.h"
#include "crossdyn/params.h"
#include "io/h5util_impl.h"
#include "io/xdmf_impl.h"

typedef enum { XG_STATIC, XG_TEMPORAL } xg_kind;

typedef struct {
  const char *name;  /* grid name in ParaView */
  const char *group; /* the group whose datasets are the arrays */
  const char *x;     /* the x axis (rank 1) */
  const char *time;  /* the time-like axis, or NULL (XG_STATIC) */
  xg_kind kind;
} xg_spec;

static const xg_spec specs[] = {
    {"pass", "/pass", "/mesh/x", NULL, XG_STATIC},
    {"pass_fields", "/pass/fields", "/mesh/x", "/pass/fields/t_field",
     XG_TEMPORAL},
    {"pass_probes", "/pass/probes", "/pass/probes/x_probe", "/pass/t",
     XG_TEMPORAL},
    {"longterm", "/longterm", "/mesh/x", "/longterm/cycle", XG_TEMPORAL},
    {"trajectory", "/trajectory", "/trajectory/x", NULL, XG_STATIC},
    {"campaign", "/campaign", "/campaign/x", "/campaign/tonnage_mt",
     XG_TEMPORAL},
    {"compare", "/compare", "/campaign/x", "/campaign/tonnage_mt",
     XG_TEMPORAL},
};

#define XG_MAX_VARS 64
#define XG_NAME_MAX 128

/* One grid being written. */
typedef struct {
  const xg_spec *s;
  hsize_t nx, nt;
  double *t; /* nt time values (XG_TEMPORAL) */
  size_t n_vars;
  char vars[XG_MAX_VARS][XG_NAME_MAX];
  unsigned prec[XG_MAX_VARS]; /* bytes per value: 4 or 8 */
} xg_grid;

typedef struct {
  hid_t file;
  FILE *out;
  char href[2 * XD_PATH_MAX]; /* the HDF5 file's base name, XML-escaped */
  const char *xmf;            /* for messages */
  xd_error *err;
} xg_writer;

/* Does path exist (every component)? */
static int exists(hid_t file, const char *path) {
  char buf[512];
  size_t n = strlen(path);
  if (n >= sizeof buf) return 0;
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; ++i) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    int ok = H5Lexists(file, buf, H5P_DEFAULT) > 0;
    buf[i] = c;
    if (!ok) return 0;
  }
  return 1;
}

/* Extents of a float dataset at loc/name: its rank (1 or 2), or 0 when it
 * is not a float dataset of rank 1 or 2. */
static int float_dims(hid_t loc, const char *name, hsize_t dims[2],
                      unsigned *prec) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return 0;
  hid_t ty = H5Dget_type(ds);
  int rank = 0;
  if (ty >= 0 && H5Tget_class(ty) == H5T_FLOAT) {
    *prec = (unsigned)H5Tget_size(ty);
    if (xd_h5_dims(ds, 1, dims) == 0)
      rank = 1;
    else if (xd_h5_dims(ds, 2, dims) == 0)
      rank = 2;
  }
  if (ty >= 0) H5Tclose(ty);
  H5Dclose(ds);
  return rank;
}

static const char *base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

/* H5Literate callback: keep the group's datasets of the grid's shape. */
static herr_t collect_cb(hid_t g, const char *name, const H5L_info_t *info,
                         void *data) {
  xg_grid *gr = data;
  (void)info;
  if (!strcmp(name, "x") || !strcmp(name, base_name(gr->s->x)) ||
      (gr->s->time && !strcmp(name, base_name(gr->s->time))) ||
      strlen(name) >= XG_NAME_MAX || gr->n_vars >= XG_MAX_VARS ||
      strpbrk(name, "<>&\"'"))
    return 0;
  hsize_t d[2] = {0, 0};
  unsigned prec = 8;
  int rank = float_dims(g, name, d, &prec);
  int ok = gr->s->kind == XG_STATIC ? rank == 1 && d[0] == gr->nx
                                    : rank == 2 && d[0] == gr->nt &&
                                          d[1] == gr->nx;
  if (ok) {
    snprintf(gr->vars[gr->n_vars], XG_NAME_MAX, "%s", name);
    gr->prec[gr->n_vars++] = prec == 4 ? 4 : 8;
  }
  return 0;
}

/* Read the time values of a temporal grid. */
static int read_time(xg_writer *w, xg_grid *gr) {
  gr->t = xd_calloc(gr->nt ? gr->nt : 1, sizeof *gr->t, w->err);
  if (!gr->t) return XD_ERR_NOMEM;
  hid_t ds = H5Dopen2(w->file, gr->s->time, H5P_DEFAULT);
  if (ds < 0 || (gr->nt && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                   H5P_DEFAULT, gr->t) < 0)) {
    if (ds >= 0) H5Dclose(ds);
    return xd_error_set(w->err, XD_ERR_IO, "XDMF sidecar '%s': cannot read "
                        "%s", w->xmf, gr->s->time);
  }
  H5Dclose(ds);
  return XD_OK;
}

/* Fill gr for spec s: XD_OK with gr->n_vars == 0 when s does not apply. */
static int scan(xg_writer *w, const xg_spec *s, xg_grid *gr) {
  memset(gr, 0, sizeof *gr);
  gr->s = s;
  if (!exists(w->file, s->group) || !exists(w->file, s->x) ||
      (s->time && !exists(w->file, s->time)))
    return XD_OK;
  hsize_t d[2];
  unsigned prec;
  if (float_dims(w->file, s->x, d, &prec) != 1 || d[0] == 0) return XD_OK;
  gr->nx = d[0];
  if (s->time) {
    if (float_dims(w->file, s->time, d, &prec) != 1 || d[0] == 0)
      return XD_OK;
    gr->nt = d[0];
  }
  hid_t g = H5Gopen2(w->file, s->group, H5P_DEFAULT);
  if (g < 0) return XD_OK;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect_cb, gr);
  H5Gclose(g);
  if (gr->n_vars && s->kind == XG_TEMPORAL) return read_time(w, gr);
  return XD_OK;
}

static void put_item(const xg_writer *w, const char *dims, unsigned prec,
                     const char *path) {
  fprintf(w->out,
          "<DataItem Dimensions=\"%s\" NumberType=\"Float\" Precision=\"%u\" "
          "Format=\"HDF\">%s:%s</DataItem>\n",
          dims, prec, w->href, path);
}

/* The mesh: n_x points at (x, 0, 0); y and z are 0 * x (an XDMF
 * Function, evaluated by the reader). */
static void put_mesh(const xg_writer *w, const xg_grid *gr) {
  char dx[32];
  snprintf(dx, sizeof dx, "%llu", (unsigned long long)gr->nx);
  fprintf(w->out,
          "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%s\" "
          "NodesPerElement=\"1\"/>\n<Geometry GeometryType=\"X_Y_Z\">\n", dx);
  put_item(w, dx, 8, gr->s->x);
  for (int k = 0; k < 2; ++k) {
    fprintf(w->out, "<DataItem ItemType=\"Function\" Function=\"0 * $0\" "
                    "Dimensions=\"%s\">\n", dx);
    put_item(w, dx, 8, gr->s->x);
    fprintf(w->out, "</DataItem>\n");
  }
  fprintf(w->out, "</Geometry>\n");
}

/* The arrays of one grid; row >= 0: that row of the (n_t, n_x) datasets. */
static void put_attrs(const xg_writer *w, const xg_grid *gr, long long row) {
  char path[1024], dims[64];
  unsigned long long nx = gr->nx, nt = gr->nt;
  for (size_t i = 0; i < gr->n_vars; ++i) {
    xd_h5_join(path, sizeof path, gr->s->group, gr->vars[i]);
    fprintf(w->out, "<Attribute Name=\"%s\" AttributeType=\"Scalar\" "
                    "Center=\"Node\">\n", gr->vars[i]);
    if (gr->s->kind == XG_STATIC) {
      snprintf(dims, sizeof dims, "%llu", nx);
    } else {
      fprintf(w->out,
              "<DataItem ItemType=\"HyperSlab\" Dimensions=\"%llu\">\n"
              "<DataItem Dimensions=\"3 2\" Format=\"XML\">%lld 0 1 1 1 "
              "%llu</DataItem>\n", nx, row, nx);
      snprintf(dims, sizeof dims, "%llu %llu", nt, nx);
    }
    put_item(w, dims, gr->prec[i], path);
    if (gr->s->kind == XG_TEMPORAL) fprintf(w->out, "</DataItem>\n");
    fprintf(w->out, "</Attribute>\n");
  }
}

static void put_grid(const xg_writer *w, const xg_grid *gr) {
  if (gr->s->kind != XG_TEMPORAL) {
    fprintf(w->out, "<Grid Name=\"%s\" GridType=\"Uniform\">\n", gr->s->name);
    put_mesh(w, gr);
    put_attrs(w, gr, -1);
    fprintf(w->out, "</Grid>\n");
    return;
  }
  fprintf(w->out, "<Grid Name=\"%s\" GridType=\"Collection\" "
                  "CollectionType=\"Temporal\">\n", gr->s->name);
  for (hsize_t k = 0; k < gr->nt; ++k) {
    fprintf(w->out, "<Grid Name=\"%s_%llu\" GridType=\"Uniform\">\n"
                    "<Time Value=\"%.17g\"/>\n", gr->s->name,
            (unsigned long long)k, gr->t[k]);
    put_mesh(w, gr);
    put_attrs(w, gr, (long long)k);
    fprintf(w->out, "</Grid>\n");
  }
  fprintf(w->out, "</Grid>\n");
}

/* The base name of path, XML-escaped, into buf. */
static void escape_base(char *buf, size_t n, const char *path) {
  const char *s = base_name(path);
  size_t k = 0;
  for (; *s && k + 7 < n; ++s) {
    const char *e = *s == '&'   ? "&amp;"
                    : *s == '<' ? "&lt;"
                    : *s == '>' ? "&gt;"
                    : *s == '"' ? "&quot;"
                                : NULL;
    if (e) {
      memcpy(buf + k, e, strlen(e));
      k += strlen(e);
    } else {
      buf[k++] = *s;
    }
  }
  buf[k] = '\0';
}

/* Write every grid that applies into w->out; *n_grids counts them. */
static int write_grids(xg_writer *w, size_t *n_grids) {
  int rc = XD_OK;
  *n_grids = 0;
  fprintf(w->out, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM "
                  "\"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n<Domain>\n");
  for (size_t i = 0; rc == XD_OK && i < sizeof specs / sizeof specs[0]; ++i) {
    xg_grid *gr = xd_calloc(1, sizeof *gr, w->err);
    if (!gr) return XD_ERR_NOMEM;
    rc = scan(w, &specs[i], gr);
    if (rc == XD_OK && gr->n_vars) {
      put_grid(w, gr);
      ++*n_grids;
    }
    free(gr->t);
    free(gr);
  }
  fprintf(w->out, "</Domain>\n</Xdmf>\n");
  return rc;
}

static int io_fail(const char *xmf, const char *what, xd_error *err) {
  return xd_error_set(err, XD_ERR_IO, "XDMF sidecar: cannot %s '%s': %s",
                      what, xmf, strerror(errno));
}

/* Write partial from the open file; *n_grids as in write_grids. */
static int write_partial(xg_writer *w, const char *partial, size_t *n_grids) {
  w->out = fopen(partial, "w");
  if (!w->out) return io_fail(partial, "create", w->err);
  int rc = write_grids(w, n_grids);
  int bad = ferror(w->out);
  if (fclose(w->out) != 0 || bad)
    rc = rc != XD_OK ? rc : io_fail(partial, "write", w->err);
  w->out = NULL;
  return rc;
}

int xd_xdmf_sidecar(const char *h5path, xd_error *err) {
  char xmf[XD_PATH_MAX + 8];
  if (!h5path || snprintf(xmf, sizeof xmf, "%s.xmf", h5path) >= (int)sizeof xmf)
    return xd_error_set(err, XD_ERR_INPUT, "XDMF sidecar: bad file name");
  xd_partial part;
  XD_TRY(xd_partial_begin(&part, xmf, 0, err));
  xg_writer w = {-1, NULL, "", xmf, err};
  escape_base(w.href, sizeof w.href, h5path);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  w.file = H5Fopen(h5path, H5F_ACC_RDONLY, H5P_DEFAULT);
  int rc = XD_OK;
  size_t n_grids = 0;
  if (w.file < 0) {
    xd_h5_ctx c = {h5path, err};
    rc = xd_h5_fail(&c, XD_ERR_IO, "open (for its XDMF sidecar)", NULL, NULL);
  } else {
    rc = write_partial(&w, part.path, &n_grids);
    H5Fclose(w.file);
  }
  xd_h5_quiet_end(&q);
  if (rc == XD_OK && n_grids == 0) {
    xd_partial_end(&part, XD_ERR_IO, err); /* removed, err untouched */
    remove(xmf); /* a sidecar of an older file of that name */
    return XD_OK;
  }
  return xd_partial_end(&part, rc, err);
}
