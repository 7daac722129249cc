/* gf_fuzz.h - shared helpers of granflow's libFuzzer harnesses (tests only, not part of the kit).

   A harness defines LLVMFuzzerTestOneInput and decodes the bytes with gff_*:
     gff_in in = gff_begin(data, size);
     gf_real phi = gff_real(&in, 0, 1.6);   mostly inside [lo, hi]; sometimes NaN, +-Inf, 0, -0,
                                            huge, tiny, subnormal, the ends, or raw bits
     int n = gff_int(&in, 1, 64);           an int in [lo, hi] (ends and out-of-range included)
   Oracles (each failure prints what and where, then abort()s: libFuzzer reports a crash):
     gff_status(st, "fn")                   st is one of GF_STATUS_LIST
     gff_finite(x, n, "what")               every entry finite (use whenever the status is GF_OK)
     gff_untouched_or_finite(x, n, "what")  after a failure: each entry is the sentinel or finite
     gff_why(why, "fn")                     a NUL within 128 bytes
   Build without libFuzzer (replay of saved inputs only): -DGFF_STANDALONE adds a main() that runs
   every file named on the command line through the harness. */
#ifndef GF_FUZZ_H
#define GF_FUZZ_H
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define GFF_FN static __attribute__((unused))
#else
#define GFF_FN static
#endif
/* -DGFF_TRACE: harnesses print what they call (to debug a saved input) */
#ifdef GFF_TRACE
#define GFF_T(...) fprintf(stderr, __VA_ARGS__)
#else
#define GFF_T(...) ((void)0)
#endif
#define GFF_SENTINEL GF_R(-12345.25)

typedef struct gff_in {
    const uint8_t *d;
    size_t n, i;
} gff_in;

GFF_FN gff_in gff_begin(const uint8_t *d, size_t n) {
    gff_in in;
    in.d = d;
    in.n = n;
    in.i = 0;
    return in;
}

GFF_FN unsigned gff_u8(gff_in *in) { return in->i < in->n ? in->d[in->i++] : 0u; }

GFF_FN uint32_t gff_u32(gff_in *in) {
    uint32_t v = 0;
    int k;
    for (k = 0; k < 4; k++) v = (v << 8) | (uint32_t)gff_u8(in);
    return v;
}

GFF_FN uint64_t gff_u64(gff_in *in) { return ((uint64_t)gff_u32(in) << 32) | gff_u32(in); }

GFF_FN int gff_left(const gff_in *in) { return in->i < in->n; }

/* An int in [lo, hi] most of the time; selector 250..255 give the ends, 0, -1, lo-1, hi+1. */
GFF_FN int gff_int(gff_in *in, int lo, int hi) {
    unsigned sel = gff_u8(in);
    uint32_t r;
    if (sel >= 250) {
        switch (sel) {
        case 250: return lo;
        case 251: return hi;
        case 252: return 0;
        case 253: return -1;
        case 254: return lo > -2147483647 ? lo - 1 : lo;
        default: return hi < 2147483647 ? hi + 1 : hi;
        }
    }
    r = gff_u32(in);
    if (hi <= lo) return lo;
    return lo + (int)(r % (uint32_t)((unsigned)(hi - lo) + 1u));
}

/* An int strictly in [lo, hi] (sizes that bound the run time). */
GFF_FN int gff_int_in(gff_in *in, int lo, int hi) {
    uint32_t r = gff_u32(in);
    if (hi <= lo) return lo;
    return lo + (int)(r % (uint32_t)((unsigned)(hi - lo) + 1u));
}

/* A real: ~80% uniform in [lo, hi], otherwise a special value. */
GFF_FN gf_real gff_real(gff_in *in, double lo, double hi) {
    unsigned sel = gff_u8(in);
    double v;
    if (sel < 205) {
        v = lo + (hi - lo) * ((double)gff_u32(in) / 4294967295.0);
        return (gf_real)v;
    }
    switch (sel % 17) {
    case 0: v = (double)NAN; break;
    case 1: v = (double)INFINITY; break;
    case 2: v = -(double)INFINITY; break;
    case 3: v = 0.0; break;
    case 4: v = -0.0; break;
#ifdef GRANFLOW_REAL_FLOAT
    case 5: v = 3e38; break;
    case 6: v = -3e38; break;
    case 7: v = 1e-37; break;
    case 8: v = 1e-44; break; /* subnormal float */
#else
    case 5: v = 1e300; break;
    case 6: v = -1e300; break;
    case 7: v = 1e-300; break;
    case 8: v = 4.9e-324; break; /* subnormal double */
#endif
    case 9: v = lo; break;
    case 10: v = hi; break;
    case 11: v = lo - (hi - lo) * 1e-9; break; /* just outside */
    case 12: v = hi + (hi - lo) * 1e-9; break;
    case 13: v = 1e-8 * (hi - lo) + lo; break; /* near the low end */
    case 14: v = hi - 1e-8 * (hi - lo); break; /* near the high end */
    case 15: v = -hi; break;
    default: {
        uint64_t bits = gff_u64(in);
        memcpy(&v, &bits, sizeof v); /* any double (NaN payloads too) */
    } break;
    }
    return (gf_real)v;
}

GFF_FN void gff_fail(const char *fmt, const char *a, const char *b, long k, double v) {
    fprintf(stderr, "gf_fuzz oracle: ");
    fprintf(stderr, fmt, a, b, k, v);
    fprintf(stderr, "\n");
    abort();
}

GFF_FN void gff_status(int st, const char *fn) {
#define GFF_STATUS_CASE(name, value, text) if (st == value) return;
    GF_STATUS_LIST(GFF_STATUS_CASE)
#undef GFF_STATUS_CASE
    gff_fail("%s%s returned %ld, not a gf_status (%g)", fn, "", (long)st, 0.0);
}

GFF_FN void gff_finite(const gf_real *x, size_t n, const char *what) {
    size_t k;
    for (k = 0; k < n; k++)
        if (!GF_ISFINITE(x[k])) gff_fail("%s%s[%ld] = %g is not finite after GF_OK", what, "", (long)k, (double)x[k]);
}

GFF_FN void gff_untouched_or_finite(const gf_real *x, size_t n, const char *what) {
    size_t k;
    for (k = 0; k < n; k++)
        if (!(x[k] == GFF_SENTINEL) && !GF_ISFINITE(x[k]))
            gff_fail("%s%s[%ld] = %g: non-finite written on failure", what, "", (long)k, (double)x[k]);
}

GFF_FN void gff_fill(gf_real *x, size_t n) {
    size_t k;
    for (k = 0; k < n; k++) x[k] = GFF_SENTINEL;
}

GFF_FN void gff_why(const char *why, const char *fn) {
    if (!memchr(why, 0, 128)) gff_fail("%s%s: why[] not NUL-terminated (%ld, %g)", fn, "", 0, 0.0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#ifdef GFF_STANDALONE
/* Replay driver: run each file given on the command line (no libFuzzer needed). */
int main(int argc, char **argv) {
    int k;
    for (k = 1; k < argc; k++) {
        FILE *f = fopen(argv[k], "rb");
        uint8_t *buf;
        long len;
        if (!f) { fprintf(stderr, "cannot open %s\n", argv[k]); return 2; }
        fseek(f, 0, SEEK_END);
        len = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = (uint8_t *)malloc(len > 0 ? (size_t)len : 1u);
        if (!buf || (len > 0 && fread(buf, 1, (size_t)len, f) != (size_t)len)) { fclose(f); free(buf); return 2; }
        fclose(f);
        LLVMFuzzerTestOneInput(buf, (size_t)len);
        free(buf);
    }
    return 0;
}
#endif

#ifdef GRANFLOW_MOC_H
/* Every node of an MOC node array (x, y, p, psi and the velocity pair) finite; a NULL array
   (nothing computed) passes. Shared by fuzz_moc, fuzz_moc_disc and fuzz_moc_trans. */
GFF_FN void gff_moc_nodes(const gf_moc_node *nd, size_t n, const char *what) {
    size_t k;
    if (!nd) return;
    for (k = 0; k < n; k++) gff_finite(&nd[k].x, 6, what);
}

/* Every discontinuity node (position, eta and both sides' p, psi) finite; NULL passes. */
GFF_FN void gff_disc_nodes(const gf_moc_disc_node *nd, size_t n, const char *what) {
    size_t k;
    if (!nd) return;
    for (k = 0; k < n; k++) gff_finite(&nd[k].x, 7, what);
}
#endif

#endif
