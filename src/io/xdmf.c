/* crossdyn: XDMF 2 sidecars for ParaView (docs/output.md, "ParaView").
 *
 * The sidecars are made from the committed HDF5 file itself. Every known
 * group with fields over x becomes one grid: a profile over x is one
 * Polyline through its n_x points at (x, 0, 0) (ParaView 5.11's XDMF 2
 * reader misreads the y and z axes of a 2DRectMesh/3DRectMesh and the
 * values on it); the probes are n_p separate points (Polyvertex). The
 * grid's float datasets of its shape become point arrays named "NAME
 * [UNITS]" from their `units` attribute. A time-like axis is a temporal
 * collection whose time values are that HDF5 dataset itself (TimeType
 * List) and whose child grids read one row each (HyperSlab).
 *
 * Each mesh (Topology and Geometry) and each (time, x) dataset is written
 * once at the top of the Domain and referenced from every grid (XDMF
 * `Reference`), so a child grid is its references and a row index per
 * array (about 0.7 KB for the three probe arrays).
 *
 * One sidecar holds one time axis, as ParaView's reader takes the union of
 * the time values of all the grids of a file: FILE.xmf holds the profiles
 * (the static grids and the one time axis of the file: t_field, cycle or
 * tonnage; /campaign and /compare share theirs; no file has two of them,
 * as a lifecycle writes no /pass), FILE.probes.xmf the probes over
 * /pass/t. */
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
  int sidecar; /* index into sidecar_suffix */
} xg_spec;

/* FILE.xmf: profiles (Polyline); FILE.probes.xmf: the probes (points) */
static const char *const sidecar_suffix[] = {".xmf", ".probes.xmf"};
#define XG_N_SIDECARS 2
#define XG_PROBES 1

static const xg_spec specs[] = {
    {"pass", "/pass", "/mesh/x", NULL, XG_STATIC, 0},
    {"static", "/static", "/mesh/x", NULL, XG_STATIC, 0},
    {"pass_fields", "/pass/fields", "/mesh/x", "/pass/fields/t_field",
     XG_TEMPORAL, 0},
    {"pass_probes", "/pass/probes", "/pass/probes/x_probe", "/pass/t",
     XG_TEMPORAL, XG_PROBES},
    {"longterm", "/longterm", "/mesh/x", "/longterm/cycle", XG_TEMPORAL, 0},
    {"trajectory", "/trajectory", "/trajectory/x", NULL, XG_STATIC, 0},
    {"campaign", "/campaign", "/campaign/x", "/campaign/tonnage_mt",
     XG_TEMPORAL, 0},
    {"compare", "/compare", "/campaign/x", "/campaign/tonnage_mt", XG_TEMPORAL,
     0},
};
#define XG_N_SPECS (sizeof specs / sizeof specs[0])

#define XG_MAX_VARS 64
#define XG_NAME_MAX 128
#define XG_LABEL_MAX 192

/* One grid being written. */
typedef struct {
  const xg_spec *s;
  hsize_t nx, nt;
  unsigned x_prec, t_prec; /* bytes per value of x and of the time axis */
  char t_units[64];
  size_t n_vars;
  char vars[XG_MAX_VARS][XG_NAME_MAX];
  char label[XG_MAX_VARS][XG_LABEL_MAX]; /* "name [units]", XML-escaped */
  unsigned prec[XG_MAX_VARS];            /* bytes per value: 4 or 8 */
  unsigned mesh;                         /* its Topology/Geometry, from 1 */
  unsigned item0; /* its first Domain DataItem (XG_TEMPORAL), from 1 */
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

/* s, XML-escaped, into buf (truncated to fit). */
static void escape(char *buf, size_t n, const char *s) {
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

/* Extents of a float dataset at loc/name: its rank (1 or 2), or 0 when it
 * is not a float dataset of rank 1 or 2; units (n > 0) its units
 * attribute, "" when it has none. */
static int float_dims(hid_t loc, const char *name, hsize_t dims[2],
                      unsigned *prec, char *units, size_t n) {
  if (n) units[0] = '\0';
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return 0;
  hid_t ty = H5Dget_type(ds);
  int rank = 0;
  if (ty >= 0 && H5Tget_class(ty) == H5T_FLOAT) {
    *prec = H5Tget_size(ty) == 4 ? 4 : 8;
    if (xd_h5_dims(ds, 1, dims) == 0)
      rank = 1;
    else if (xd_h5_dims(ds, 2, dims) == 0)
      rank = 2;
    if (rank && n && xd_h5_read_attr_string(ds, "units", units, n) != 1)
      units[0] = '\0';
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
  char units[64], label[XG_NAME_MAX + 80];
  int rank = float_dims(g, name, d, &prec, units, sizeof units);
  int ok = gr->s->kind == XG_STATIC
               ? rank == 1 && d[0] == gr->nx
               : rank == 2 && d[0] == gr->nt && d[1] == gr->nx;
  if (ok) {
    size_t i = gr->n_vars++;
    snprintf(gr->vars[i], XG_NAME_MAX, "%s", name);
    if (units[0])
      snprintf(label, sizeof label, "%s [%s]", name, units);
    else
      snprintf(label, sizeof label, "%s", name);
    escape(gr->label[i], XG_LABEL_MAX, label);
    gr->prec[i] = prec;
  }
  return 0;
}

/* Fill gr for spec s: gr->n_vars == 0 when s does not apply. */
static void scan(xg_writer *w, const xg_spec *s, xg_grid *gr) {
  memset(gr, 0, sizeof *gr);
  gr->s = s;
  if (!exists(w->file, s->group) || !exists(w->file, s->x) ||
      (s->time && !exists(w->file, s->time)))
    return;
  hsize_t d[2];
  if (float_dims(w->file, s->x, d, &gr->x_prec, NULL, 0) != 1 || d[0] == 0)
    return;
  gr->nx = d[0];
  if (s->time) {
    char u[64];
    if (float_dims(w->file, s->time, d, &gr->t_prec, u, sizeof u) != 1 ||
        d[0] == 0)
      return;
    gr->nt = d[0];
    escape(gr->t_units, sizeof gr->t_units, u);
  }
  hid_t g = H5Gopen2(w->file, s->group, H5P_DEFAULT);
  if (g < 0) return;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect_cb, gr);
  H5Gclose(g);
}

static void put_item(const xg_writer *w, const char *dims, unsigned prec,
                     const char *path) {
  fprintf(w->out,
          "<DataItem Dimensions=\"%s\" NumberType=\"Float\" Precision=\"%u\" "
          "Format=\"HDF\">%s:%s</DataItem>\n",
          dims, prec, w->href, path);
}

/* The shared mesh of gr, written once: n_x points at (x, 0, 0), y and z
 * 0 * x (an XDMF Function, evaluated by the reader); one Polyline through
 * them in the order of x (a profile; ParaView's reader makes its
 * connectivity 0 .. n_x - 1 itself), or n_x vertices (the probes). */
static void put_mesh(const xg_writer *w, const xg_grid *gr, int line) {
  unsigned long long nx = gr->nx;
  char dx[32];
  snprintf(dx, sizeof dx, "%llu", nx);
  if (line) { /* no connectivity: the reader's default, 0 .. n_x - 1 */
    fprintf(w->out,
            "<Topology TopologyType=\"Polyline\" NumberOfElements="
            "\"1\" NodesPerElement=\"%llu\"/>\n",
            nx);
  } else {
    fprintf(w->out,
            "<Topology TopologyType=\"Polyvertex\" NumberOfElements="
            "\"%llu\" NodesPerElement=\"1\"/>\n",
            nx);
  }
  fprintf(w->out, "<Geometry GeometryType=\"X_Y_Z\">\n");
  put_item(w, dx, gr->x_prec, gr->s->x);
  for (int k = 0; k < 2; ++k) {
    fprintf(w->out,
            "<DataItem ItemType=\"Function\" Function=\"0 * $0\" "
            "Dimensions=\"%s\">\n",
            dx);
    put_item(w, dx, gr->x_prec, gr->s->x);
    fprintf(w->out, "</DataItem>\n");
  }
  fprintf(w->out, "</Geometry>\n");
}

/* The shared parts at the top of the Domain: the meshes (one per x
 * dataset) and the (time, x) datasets; sets each grid's mesh and item0. */
static void put_shared(const xg_writer *w, xg_grid *grs, size_t n, int line) {
  unsigned n_mesh = 0, n_items = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < i && !grs[i].mesh; ++j)
      if (!strcmp(grs[j].s->x, grs[i].s->x)) grs[i].mesh = grs[j].mesh;
    if (!grs[i].mesh) {
      put_mesh(w, &grs[i], line);
      grs[i].mesh = ++n_mesh;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (grs[i].s->kind != XG_TEMPORAL) continue;
    char dims[64], path[1024];
    snprintf(dims, sizeof dims, "%llu %llu", (unsigned long long)grs[i].nt,
             (unsigned long long)grs[i].nx);
    grs[i].item0 = n_items + 1;
    for (size_t v = 0; v < grs[i].n_vars; ++v, ++n_items) {
      xd_h5_join(path, sizeof path, grs[i].s->group, grs[i].vars[v]);
      put_item(w, dims, grs[i].prec[v], path);
    }
  }
}

/* A grid's references to its mesh and its arrays; row >= 0: that row of
 * the shared (n_t, n_x) datasets. */
static void put_body(const xg_writer *w, const xg_grid *gr, long long row) {
  fprintf(w->out,
          "<Topology Reference=\"/Xdmf/Domain/Topology[%u]\"/>"
          "<Geometry Reference=\"/Xdmf/Domain/Geometry[%u]\"/>\n",
          gr->mesh, gr->mesh);
  unsigned long long nx = gr->nx;
  char path[1024], dims[32];
  snprintf(dims, sizeof dims, "%llu", nx);
  for (size_t i = 0; i < gr->n_vars; ++i) {
    fprintf(w->out, "<Attribute Name=\"%s\">", gr->label[i]);
    if (row < 0) {
      fprintf(w->out, "\n");
      xd_h5_join(path, sizeof path, gr->s->group, gr->vars[i]);
      put_item(w, dims, gr->prec[i], path);
    } else {
      fprintf(w->out,
              "<DataItem ItemType=\"HyperSlab\" Dimensions=\"%llu\">"
              "<DataItem Dimensions=\"3 2\">%lld 0 1 1 1 %llu</DataItem>"
              "<DataItem Reference=\"/Xdmf/Domain/DataItem[%zu]\"/>"
              "</DataItem>",
              nx, row, nx, gr->item0 + i);
    }
    fprintf(w->out, "</Attribute>\n");
  }
}

static void put_grid(const xg_writer *w, const xg_grid *gr) {
  if (gr->s->kind != XG_TEMPORAL) {
    fprintf(w->out, "<Grid Name=\"%s\" GridType=\"Uniform\">\n", gr->s->name);
    put_body(w, gr, -1);
    fprintf(w->out, "</Grid>\n");
    return;
  }
  char dt[32];
  snprintf(dt, sizeof dt, "%llu", (unsigned long long)gr->nt);
  fprintf(w->out,
          "<Grid Name=\"%s\" GridType=\"Collection\" "
          "CollectionType=\"Temporal\">\n<Information Name=\"time\" "
          "Value=\"%s [%s]\"/>\n<Time TimeType=\"List\">\n",
          gr->s->name, base_name(gr->s->time), gr->t_units);
  put_item(w, dt, gr->t_prec, gr->s->time);
  fprintf(w->out, "</Time>\n");
  for (hsize_t k = 0; k < gr->nt; ++k) {
    fprintf(w->out, "<Grid>");
    put_body(w, gr, (long long)k);
    fprintf(w->out, "</Grid>\n");
  }
  fprintf(w->out, "</Grid>\n");
}

/* Write sidecar `which` of the grids that apply (n of them) into w->out. */
static void write_grids(xg_writer *w, xg_grid *grs, size_t n, int which) {
  fprintf(w->out, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM "
                  "\"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n<Domain>\n");
  put_shared(w, grs, n, which != XG_PROBES);
  for (size_t i = 0; i < n; ++i)
    put_grid(w, &grs[i]);
  fprintf(w->out, "</Domain>\n</Xdmf>\n");
}

static int io_fail(const char *xmf, const char *what, xd_error *err) {
  return xd_error_set(err, XD_ERR_IO, "XDMF sidecar: cannot %s '%s': %s", what,
                      xmf, strerror(errno));
}

/* Write partial from the grids (see write_grids). */
static int write_partial(xg_writer *w, const char *partial, xg_grid *grs,
                         size_t n, int which) {
  w->out = fopen(partial, "w");
  if (!w->out) return io_fail(partial, "create", w->err);
  write_grids(w, grs, n, which);
  int bad = ferror(w->out);
  int rc =
      fclose(w->out) != 0 || bad ? io_fail(partial, "write", w->err) : XD_OK;
  w->out = NULL;
  return rc;
}

/* Sidecar `which` of the open file h5path: written when a grid applies,
 * else a stale one of an older file of that name is removed. */
static int write_sidecar(xg_writer *w, const char *h5path, int which,
                         xg_grid *grs) {
  char xmf[XD_PATH_MAX + 16];
  if (snprintf(xmf, sizeof xmf, "%s%s", h5path, sidecar_suffix[which]) >=
      (int)sizeof xmf)
    return xd_error_set(w->err, XD_ERR_INPUT, "XDMF sidecar: bad file name");
  xd_partial part;
  XD_TRY(xd_partial_begin(&part, xmf, 0, w->err));
  size_t n = 0;
  for (size_t i = 0; i < XG_N_SPECS; ++i) {
    if (specs[i].sidecar != which) continue;
    scan(w, &specs[i], &grs[n]);
    if (grs[n].n_vars) ++n;
  }
  if (n == 0) {
    xd_partial_end(&part, XD_ERR_IO, w->err); /* removed, err untouched */
    remove(xmf);
    return XD_OK;
  }
  w->xmf = xmf;
  int rc = write_partial(w, part.path, grs, n, which);
  return xd_partial_end(&part, rc, w->err);
}

int xd_xdmf_sidecar(const char *h5path, xd_error *err) {
  if (!h5path || strlen(h5path) >= XD_PATH_MAX)
    return xd_error_set(err, XD_ERR_INPUT, "XDMF sidecar: bad file name");
  xg_grid *grs = xd_calloc(XG_N_SPECS, sizeof *grs, err);
  if (!grs) return XD_ERR_NOMEM;
  xg_writer w = {-1, NULL, "", "", err};
  escape(w.href, sizeof w.href, base_name(h5path));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  w.file = H5Fopen(h5path, H5F_ACC_RDONLY, H5P_DEFAULT);
  int rc = XD_OK;
  if (w.file < 0) {
    xd_h5_ctx c = {h5path, err};
    rc = xd_h5_fail(&c, XD_ERR_IO, "open (for its XDMF sidecar)", NULL, NULL);
  } else {
    for (int k = 0; rc == XD_OK && k < XG_N_SIDECARS; ++k)
      rc = write_sidecar(&w, h5path, k, grs);
    H5Fclose(w.file);
  }
  xd_h5_quiet_end(&q);
  free(grs);
  return rc;
}
