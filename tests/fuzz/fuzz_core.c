/* libFuzzer harness: the core of granflow.h (base layer and the constitutive section):
   gf_solve2, size arithmetic, gf_wall_psi_bar, ... on decoded (often hostile) reals.
   Oracle: see gf_fuzz.h. Run by tests/check_fuzz.sh. */
#define GRANFLOW_IMPLEMENTATION
#include "granflow.h"
#include "gf_fuzz.h"

static void fuzz_solve2(gff_in *in) {
    gf_real c[6], xy[2];
    int k;
    gf_status st;
    for (k = 0; k < 6; k++) c[k] = gff_real(in, -10, 10);
    gff_fill(xy, 2);
    st = gf_solve2(c[0], c[1], c[2], c[3], c[4], c[5], &xy[0], &xy[1]);
    gff_status(st, "gf_solve2");
    if (st == GF_OK) gff_finite(xy, 2, "gf_solve2 x,y");
    else gff_untouched_or_finite(xy, 2, "gf_solve2 x,y");
    if (st != GF_OK && st != GF_ESINGULAR && st != GF_ENONFINITE) {
        gff_fail("%s%s: status %ld is not GF_OK/GF_ESINGULAR/GF_ENONFINITE (%g)", "gf_solve2", "", (long)st, 0.0);
    }
}

static void fuzz_sizes(gff_in *in) {
    size_t a = (size_t)gff_u64(in), b = (size_t)gff_u64(in), r = 0;
    if (gf_size_mul(a, b, &r)) {
        if (a != 0 && r / a != b) gff_fail("%s%s: gf_size_mul wrong (%ld, %g)", "", "", 0, 0.0);
    } else if (a == 0 || b <= (size_t)-1 / a) {
        gff_fail("%s%s: gf_size_mul false overflow (%ld, %g)", "", "", 0, 0.0);
    }
    if (gf_size_add(a, b, &r)) {
        if (r < a) gff_fail("%s%s: gf_size_add wrapped (%ld, %g)", "", "", 0, 0.0);
    } else if (b <= (size_t)-1 - a) {
        gff_fail("%s%s: gf_size_add false overflow (%ld, %g)", "", "", 0, 0.0);
    }
}

static void fuzz_wall(gff_in *in) {
    gf_real phi = gff_real(in, 0, 1.6), phi_w = gff_real(in, 0, 1.6), out = GFF_SENTINEL;
    int passive = (int)(gff_u8(in) & 1u);
    gf_status st = gf_wall_psi_bar(phi, phi_w, passive, &out);
    gff_status(st, "gf_wall_psi_bar");
    if (st == GF_OK) gff_finite(&out, 1, "gf_wall_psi_bar");
    else gff_untouched_or_finite(&out, 1, "gf_wall_psi_bar");
    gff_status(gf_wall_psi_bar(phi, phi_w, passive, NULL), "gf_wall_psi_bar(NULL)");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    gff_in in = gff_begin(data, size);
    while (gff_left(&in)) {
        switch (gff_u8(&in) % 3) {
        case 0: fuzz_solve2(&in); break;
        case 1: fuzz_sizes(&in); break;
        default: fuzz_wall(&in); break;
        }
    }
    return 0;
}
