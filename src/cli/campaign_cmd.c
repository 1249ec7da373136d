/* crossdyn CLI: the campaign command (docs/campaign.md).
 *
 *   crossdyn campaign TRAJ1.h5 ... TRAJn.h5 -o CAMP.h5 [--compare LIFE.h5]
 *                     [--set campaign.KEY=VALUE]...
 *
 * The trajectories of one crossing at growing tonnage as settlement growth
 * relative to the first campaign, and, with --compare, the same for the
 * simulated lifecycle LIFE.h5 band-passed as the measurements. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_impl.h"
#include "cli/measure_cmd.h"
#include "crossdyn/campaign.h"

static const char campaign_usage[] =
    "usage: crossdyn campaign TRAJ1.h5 TRAJ2.h5 ... -o CAMP.h5 [--compare "
    "LIFE.h5]\n"
    "                         [--case CASE] [--set campaign.KEY=VALUE]...\n"
    "\n"
    "The wheel trajectories of one crossing at growing tonnage (files of\n"
    "crossdyn trajectory, at least 2, one band) as settlement growth since\n"
    "the first campaign: depth at the nose, trough position, wave length,\n"
    "growth rates and the Table 5 intensities (docs/campaign.md).\n"
    "\n"
    "  --compare LIFE.h5        a lifecycle (crossdyn run --set\n"
    "                           longterm.cycles=...): its wheel trajectories\n"
    "                           at the campaigns' tonnages, band-passed alike\n"
    "  --case CASE              the [campaign] section of CASE (default: the\n"
    "                           embedded default case's)\n"
    "  --set campaign.KEY=VALUE reference_start, reference_end (the levelling\n"
    "                           zone from the nose), search_half_width,\n"
    "                           wave_fraction\n"
    "  -o CAMP.h5               the campaign (written as CAMP.h5.partial)\n"
    "  --quiet                  no summary\n";

/* The [campaign] keys: those of --case CASE (default: the embedded default
 * case) with the --set. */
static int campaign_params(const xd_cli_measure_args *a, xd_campaign_params *p,
                           xd_error *err) {
  xd_case *c = NULL;
  xd_params *all = xd_calloc(1, sizeof *all, err);
  if (!all) return XD_ERR_NOMEM;
  const char *sections[] = {"campaign", NULL};
  int rc = a->case_path ? xd_case_load_file(a->case_path, &c, err)
                        : xd_case_load_default(&c, err);
  if (rc == XD_OK) rc = xd_cli_apply_sets(c, a, sections, err);
  if (rc == XD_OK) rc = xd_case_resolve(c, all, NULL, err);
  if (rc == XD_OK) *p = all->campaign;
  xd_case_destroy(&c);
  free(all);
  return rc;
}

static void summary(const xd_campaign *c, const char *out) {
  printf("campaign: %zu campaigns (%zu trajectories) of '%s', %.4g..%.4g Mt, "
         "%zu nodes (%.4g..%.4g m from the nose)\n",
         c->n_camp, c->n_in, c->in[0].crossing, c->tonnage[0] / 1e9,
         c->tonnage[c->n_camp - 1] / 1e9, c->n_x, c->x_rel[0],
         c->x_rel[c->n_x - 1]);
  for (size_t k = 0; k < c->n_camp; ++k) {
    printf("  %8.4g Mt  nose %7.3f mm", c->tonnage[k] / 1e9,
           c->nose_depth[k] * 1e3);
    if (c->trough_position[k] != XD_CAMPAIGN_NONE)
      printf("  trough %+.3f m  wave %.3f m", c->trough_position[k],
             c->wave_length[k]);
    if (c->sim)
      printf("  sim nose %7.3f mm  rms %.3f mm", c->sim->nose_depth[k] * 1e3,
             c->sim->rms[k] * 1e3);
    printf("\n");
  }
  printf("  growth at the nose %.4g mm per 10 Mt (first to last), %.4g mm "
         "per Mt (first two)\n",
         c->intensity.overall * 1e13, c->intensity.initial * 1e12);
  if (c->sim)
    printf("  less the case's wear (%.3f mm by the last): the settlement's "
           "part %.4g mm per 10 Mt measured, %.4g simulated\n",
           c->sim->wear_nose_depth[c->n_camp - 1] * 1e3,
           c->sim->settlement_intensity.overall * 1e13,
           c->sim->settlement_intensity_sim.overall * 1e13);
  printf("  wrote %s\n", out);
}

static int run_campaign(const xd_cli_measure_args *a, xd_error *err) {
  xd_campaign_params p;
  XD_TRY(campaign_params(a, &p, err));
  for (int i = 0; i < a->n_inputs; ++i) {
    const xd_cli_input in[] = {{a->inputs[i], "is an input trajectory file"},
                               {a->compare, "is the --compare file"}};
    XD_TRY(xd_cli_check_output_against(a->out, "-o", in, 2, err));
  }
  xd_campaign *c = NULL;
  int rc = xd_campaign_build(a->inputs, (size_t)a->n_inputs, &p, &c, err);
  if (rc == XD_OK && a->compare) rc = xd_campaign_compare(c, a->compare, err);
  if (rc == XD_OK) rc = xd_campaign_write(a->out, c, a->cmdline, err);
  if (rc == XD_OK && !a->quiet) summary(c, a->out);
  xd_campaign_destroy(&c);
  return rc;
}

int xd_cli_campaign(int argc, char **argv) {
  xd_cli_measure_args a;
  int code = xd_cli_measure_parse(argc, argv, campaign_usage, &a);
  if (code == 0 && !isnan(a.cycle))
    code = xd_cli_usage("campaign takes no --cycle", NULL, campaign_usage);
  if (code == 0 && !(a.cmdline = xd_cli_join_args(argc, argv))) code = 1;
  if (code == 0) {
    xd_error err;
    xd_error_clear(&err);
    int rc = run_campaign(&a, &err);
    code = rc == XD_OK ? 0 : xd_cli_fail(&err);
  }
  xd_cli_measure_free(&a);
  return code < 0 ? 0 : code;
}
