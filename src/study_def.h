/* study_def.h - the definition of a study (study.h), which the public
 * API keeps opaque. Not installed: only the library and the command
 * built with it (src/cli, and the Python extension that reuses the
 * command's sweep code) read its fields; tests, the benchmark and the
 * fuzzers may too. */
#ifndef VIBROFORCE_STUDY_DEF_H
#define VIBROFORCE_STUDY_DEF_H

#include "vibroforce/study.h"

struct vf_study {
    char name[128];
    vf_quantity quantity;
    vf_params params;          /* the model; axes override their fields */
    vf_steady_options opts;
    vf_design_problem design;  /* quantity design: all but margin and force;
                                  force_tol_n < 0 means 1 % of each force */
    vf_planar planar;          /* quantity planar: the geometry and phase (the
                                  speeds and sense are axes) */
    vf_axis axis[VF_AX_COUNT];
    int axis_set[VF_AX_COUNT]; /* given by the study (file or flags) */
    /* filled by vf_study_check */
    int order[VF_AX_COUNT], naxes; /* the axes, innermost first */
    int nown;                  /* the first nown of them are the quantity's own */
    long points, chain_length, chains;
    /* points instead of a grid: npts > 0 points, each with a value for
     * the axes pcol[0..npcols-1] (model fields or shorthands, no two of
     * one specificity naming one field), row-major in pts (malloc'ed:
     * vf_study_free_points), and a line on where they came from */
    long npts;
    int npcols, pcol[VF_AX_COUNT];
    double *pts;
    char psource[2048];
    /* quantity uq: k_c and the steady state at the study's own model,
     * where every point's k_c search and steady solve start (filled by
     * vf_study_check) */
    vf_kc nominal_kc;
    vf_steady nominal_steady;
};

/* Frees the points and sets npts to 0; safe on a study without any. */
void vf_study_free_points(vf_study *s);

#endif
