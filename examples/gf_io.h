/* gf_io.h - output and command-line helpers shared by granflow's examples and benchmarks.

   NOT part of the kit (the kit never prints, never touches files): this is the small writer the
   example programs use for CSV, SVG plots and legacy VTK, plus strict argument parsing. All
   functions are static; include it in one example file after the granflow headers.

   CSV: numbers with round-trip precision (%.17g); a non-finite number becomes an EMPTY field,
        so `nan`/`inf` never reach a file (callers should not have them in the first place).
   SVG: gfio_svg_open -> one or more gfio_svg_axes panels -> polylines, segments, arrows,
        points, text, legend -> gfio_svg_close. Non-finite points break a polyline.
   VTK: legacy ASCII UNSTRUCTURED_GRID (points, cells, point/cell scalars and vectors).
   Args: gfio_arg_* return 0 when argv[*i] is not that flag, 1 when parsed (then *i is advanced
        past the value), -1 on error after printing "error: ..." to stderr. Explicit
        out-of-range values are rejected, never mapped to a default.
   Time: gfio_seconds() is processor time of this process (clock()), which is steadier than wall
        time on a shared machine for single-threaded runs. */
#ifndef GF_IO_H
#define GF_IO_H
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#if defined(_WIN32)
#include <direct.h>
#define GFIO_MKDIR(d) _mkdir(d)
#else
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#define GFIO_MKDIR(d) mkdir(d, 0777)
#endif

#if defined(__GNUC__) || defined(__clang__)
#define GFIO_UNUSED __attribute__((unused))
#else
#define GFIO_UNUSED
#endif
#define GFIO_FN static GFIO_UNUSED

GFIO_FN int gfio_isfinite(double v) { return (v - v) == (v - v); }

/* 1 when stderr is a terminal (then a long run may show progress there). */
GFIO_FN int gfio_stderr_tty(void) {
#if defined(_WIN32)
    return 0;
#else
    return isatty(2) == 1;
#endif
}

GFIO_FN double gfio_seconds(void) { return (double)clock() / (double)CLOCKS_PER_SEC; }

/* Median of n values (sorts v in place). */
GFIO_FN double gfio_median(double *v, int n) {
    int i, j;
    if (n <= 0) return 0.0;
    for (i = 1; i < n; i++) {
        double t = v[i];
        for (j = i - 1; j >= 0 && v[j] > t; j--) v[j + 1] = v[j];
        v[j + 1] = t;
    }
    return (n % 2) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---------------------------------------------------------------------------------------------
   Files
   ------------------------------------------------------------------------------------------ */

/* mkdir -p. Returns 0 on success (or when it exists). */
GFIO_FN int gfio_mkdir(const char *dir) {
    char buf[1024];
    size_t i, n = strlen(dir);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, dir, n + 1);
    for (i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (GFIO_MKDIR(buf) != 0 && errno != EEXIST) return -1;
            buf[i] = c;
        }
    }
    return 0;
}

/* Open dir/name for writing, creating dir. Prints an error and returns NULL on failure. If path
   is not NULL it receives the full path (pathsize bytes). */
GFIO_FN FILE *gfio_open_path(const char *dir, const char *name, char *path, size_t pathsize) {
    char buf[1024];
    FILE *f;
    if (gfio_mkdir(dir) != 0) {
        fprintf(stderr, "error: cannot create directory '%s': %s\n", dir, strerror(errno));
        return NULL;
    }
    if ((size_t)snprintf(buf, sizeof buf, "%s/%s", dir, name) >= sizeof buf) {
        fprintf(stderr, "error: path too long: %s/%s\n", dir, name);
        return NULL;
    }
    f = fopen(buf, "w");
    if (!f) fprintf(stderr, "error: cannot write '%s': %s\n", buf, strerror(errno));
    if (path && pathsize) {
        strncpy(path, buf, pathsize - 1);
        path[pathsize - 1] = '\0';
    }
    return f;
}
GFIO_FN FILE *gfio_open(const char *dir, const char *name) {
    return gfio_open_path(dir, name, NULL, 0);
}

/* Close a file opened for writing; returns 0 when everything was written. */
GFIO_FN int gfio_close(FILE *f) {
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (bad) fprintf(stderr, "error: writing a file failed\n");
    return bad ? -1 : 0;
}

/* ---------------------------------------------------------------------------------------------
   CSV
   ------------------------------------------------------------------------------------------ */

/* One number, round-trip precision; empty when non-finite. */
GFIO_FN void gfio_num(FILE *f, double v) {
    if (gfio_isfinite(v)) fprintf(f, "%.17g", v);
}

/* n numbers separated by commas, then a newline. */
GFIO_FN void gfio_csv_row(FILE *f, int n, const double *v) {
    int i;
    for (i = 0; i < n; i++) {
        if (i) fputc(',', f);
        gfio_num(f, v[i]);
    }
    fputc('\n', f);
}

/* ", value" (a separator then a number) and ", text" helpers for building rows by hand. */
GFIO_FN void gfio_csv_num(FILE *f, double v) {
    fputc(',', f);
    gfio_num(f, v);
}
GFIO_FN void gfio_csv_int(FILE *f, long v) { fprintf(f, ",%ld", v); }
GFIO_FN void gfio_csv_str(FILE *f, const char *s) { fprintf(f, ",%s", s); }

/* ---------------------------------------------------------------------------------------------
   Command-line arguments
   ------------------------------------------------------------------------------------------ */

/* Parse a whole string as a finite double. */
GFIO_FN int gfio_parse_double(const char *s, double *out) {
    char *end;
    double v;
    if (!s || !*s) return 0;
    errno = 0;
    v = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !gfio_isfinite(v)) return 0;
    *out = v;
    return 1;
}

GFIO_FN int gfio_parse_long(const char *s, long *out) {
    char *end;
    long v;
    if (!s || !*s) return 0;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE) return 0;
    *out = v;
    return 1;
}

/* Is argv[i] the flag `name`? */
GFIO_FN int gfio_is(const char *arg, const char *name) { return strcmp(arg, name) == 0; }

/* Was flag given on the command line? */
GFIO_FN int gfio_given(int argc, char **argv, const char *flag) {
    int i;
    for (i = 1; i < argc; i++)
        if (gfio_is(argv[i], flag)) return 1;
    return 0;
}

/* A flag the chosen mode does not read is refused, not silently ignored: -1 with "error: FLAG
   WHY" on stderr when one of the NULL-terminated flags was given, else 0. */
GFIO_FN int gfio_refuse_flags(int argc, char **argv, const char *const *flags, const char *why) {
    for (; *flags; flags++)
        if (gfio_given(argc, argv, *flags)) {
            fprintf(stderr, "error: %s %s\n", *flags, why);
            return -1;
        }
    return 0;
}

/* --flag VALUE with VALUE a number in the interval (lo, hi) or [lo, hi]:
   open_lo/open_hi != 0 exclude the end. Returns 0 (not this flag), 1 (parsed) or -1 (error). */
GFIO_FN int gfio_arg_double(int argc, char **argv, int *i, const char *flag, double lo, int open_lo,
                            double hi, int open_hi, double *out) {
    double v;
    if (!gfio_is(argv[*i], flag)) return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "error: %s needs a value\n", flag);
        return -1;
    }
    if (!gfio_parse_double(argv[*i + 1], &v)) {
        fprintf(stderr, "error: %s expects a number, got '%s'\n", flag, argv[*i + 1]);
        return -1;
    }
    if ((open_lo ? !(v > lo) : !(v >= lo)) || (open_hi ? !(v < hi) : !(v <= hi))) {
        fprintf(stderr, "error: %s must be in %c%g, %g%c, got %s\n", flag, open_lo ? '(' : '[', lo,
                hi, open_hi ? ')' : ']', argv[*i + 1]);
        return -1;
    }
    *out = v;
    *i += 1;
    return 1;
}

/* --flag N with lo <= N <= hi. */
GFIO_FN int gfio_arg_int(int argc, char **argv, int *i, const char *flag, long lo, long hi,
                         int *out) {
    long v;
    if (!gfio_is(argv[*i], flag)) return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "error: %s needs a value\n", flag);
        return -1;
    }
    if (!gfio_parse_long(argv[*i + 1], &v) || v < lo || v > hi) {
        fprintf(stderr, "error: %s expects a whole number in [%ld, %ld], got '%s'\n", flag, lo, hi,
                argv[*i + 1]);
        return -1;
    }
    *out = (int)v;
    *i += 1;
    return 1;
}

/* --flag STRING (any non-empty string). */
GFIO_FN int gfio_arg_string(int argc, char **argv, int *i, const char *flag, const char **out) {
    if (!gfio_is(argv[*i], flag)) return 0;
    if (*i + 1 >= argc || argv[*i + 1][0] == '\0') {
        fprintf(stderr, "error: %s needs a value\n", flag);
        return -1;
    }
    *out = argv[*i + 1];
    *i += 1;
    return 1;
}

/* --flag CHOICE with CHOICE one of the NULL-terminated list; *out = its index. */
GFIO_FN int gfio_arg_choice(int argc, char **argv, int *i, const char *flag,
                            const char *const *choices, int *out) {
    int k;
    if (!gfio_is(argv[*i], flag)) return 0;
    if (*i + 1 < argc)
        for (k = 0; choices[k]; k++)
            if (strcmp(argv[*i + 1], choices[k]) == 0) {
                *out = k;
                *i += 1;
                return 1;
            }
    fprintf(stderr, "error: %s expects one of:", flag);
    for (k = 0; choices[k]; k++) fprintf(stderr, " %s", choices[k]);
    fprintf(stderr, "%s%s\n", *i + 1 < argc ? ", got " : "", *i + 1 < argc ? argv[*i + 1] : "");
    return -1;
}

/* --geometry plane|axisymmetric (conical accepted as a synonym of axisymmetric): the one spelling
   of every example; *out = 0 (GF_GEOMETRY_PLANE) or 1 (GF_GEOMETRY_AXISYMMETRIC). Same returns as
   gfio_arg_choice. */
GFIO_FN int gfio_arg_geometry(int argc, char **argv, int *i, int *out) {
    static const char *const names[] = {"plane", "axisymmetric", "conical", NULL};
    int k = 0, r = gfio_arg_choice(argc, argv, i, "--geometry", names, &k);
    if (r == 1) *out = k == 0 ? 0 : 1;
    return r;
}

/* ---------------------------------------------------------------------------------------------
   SVG plots
   ------------------------------------------------------------------------------------------ */
typedef struct gfio_svg {
    FILE *f;
    double width, height;           /* whole picture, px */
    double px, py, pw, ph;          /* current panel's plotting area, px */
    double x0, x1, y0, y1;          /* current panel's data range */
    double sx, sy;                  /* px per data unit */
    int nlegend;
} gfio_svg;

GFIO_FN double gfio_svg_X(const gfio_svg *s, double x) { return s->px + (x - s->x0) * s->sx; }
GFIO_FN double gfio_svg_Y(const gfio_svg *s, double y) { return s->py + s->ph - (y - s->y0) * s->sy; }

/* XML-escape text. */
GFIO_FN void gfio_svg_puttext(FILE *f, const char *t) {
    for (; *t; t++) {
        if (*t == '<') fputs("&lt;", f);
        else if (*t == '>') fputs("&gt;", f);
        else if (*t == '&') fputs("&amp;", f);
        else fputc(*t, f);
    }
}

GFIO_FN void gfio_svg_open(gfio_svg *s, FILE *f, double width_px, double height_px) {
    memset(s, 0, sizeof *s);
    s->f = f;
    s->width = width_px;
    s->height = height_px;
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n"
            "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            width_px, height_px, width_px, height_px);
}

/* A "nice" tick step for a range. */
GFIO_FN double gfio_tick_step(double range, int target) {
    double raw = range / (target > 0 ? target : 5), mag = 1.0, r;
    if (!(raw > 0.0) || !gfio_isfinite(raw)) return 1.0;
    while (raw >= 10.0 * mag) mag *= 10.0;
    while (raw < mag) mag /= 10.0;
    r = raw / mag;
    return (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * mag;
}

/* Min and max of the finite values among n (lo = hi = 0 when none); padded by pad * range. */
GFIO_FN void gfio_range(int n, const double *v, double pad, double *lo, double *hi) {
    int i, any = 0;
    double a = 0.0, b = 0.0;
    for (i = 0; i < n; i++) {
        if (!gfio_isfinite(v[i])) continue;
        if (!any || v[i] < a) a = v[i];
        if (!any || v[i] > b) b = v[i];
        any = 1;
    }
    if (b - a <= 0.0) {
        double d = a != 0.0 ? 0.05 * (a < 0 ? -a : a) : 1.0;
        a -= d;
        b += d;
    }
    *lo = a - pad * (b - a);
    *hi = b + pad * (b - a);
}

/* A panel: plotting area at (left, top) of size (w, h) px including room for labels; data range
   [xmin, xmax] x [ymin, ymax]; equal_aspect keeps one unit the same length on both axes (for
   meshes and fields). Draws the frame, ticks, labels and title. */
GFIO_FN void gfio_svg_axes(gfio_svg *s, double left, double top, double w, double h, double xmin,
                           double xmax, double ymin, double ymax, int equal_aspect,
                           const char *title, const char *xlabel, const char *ylabel) {
    FILE *f = s->f;
    double t, step;
    s->px = left + 70.0;
    s->py = top + 30.0;
    s->pw = w - 90.0;
    s->ph = h - 75.0;
    if (!(xmax > xmin)) xmax = xmin + 1.0;
    if (!(ymax > ymin)) ymax = ymin + 1.0;
    s->x0 = xmin;
    s->x1 = xmax;
    s->y0 = ymin;
    s->y1 = ymax;
    s->sx = s->pw / (xmax - xmin);
    s->sy = s->ph / (ymax - ymin);
    s->nlegend = 0;
    if (equal_aspect) {
        double k = s->sx < s->sy ? s->sx : s->sy;
        s->sx = s->sy = k;
        s->pw = k * (xmax - xmin);
        s->ph = k * (ymax - ymin);
    }
    fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
               "stroke=\"black\"/>\n", s->px, s->py, s->pw, s->ph);
    step = gfio_tick_step(xmax - xmin, 6);
    for (t = step * (double)(long)(xmin / step - 1.0); t <= xmax + 1e-9 * step; t += step) {
        double X;
        if (t < xmin - 1e-9 * step) continue;
        X = gfio_svg_X(s, t);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>"
                   "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"middle\">%g</text>\n",
                X, s->py + s->ph, X, s->py + s->ph + 5.0, X, s->py + s->ph + 18.0,
                (t < 0 ? -t : t) < 1e-12 * step ? 0.0 : t);
    }
    step = gfio_tick_step(ymax - ymin, 6);
    for (t = step * (double)(long)(ymin / step - 1.0); t <= ymax + 1e-9 * step; t += step) {
        double Y;
        if (t < ymin - 1e-9 * step) continue;
        Y = gfio_svg_Y(s, t);
        fprintf(f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>"
                   "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"end\">%g</text>\n",
                s->px - 5.0, Y, s->px, Y, s->px - 8.0, Y + 4.0,
                (t < 0 ? -t : t) < 1e-12 * step ? 0.0 : t);
    }
    if (title) {
        /* centred on the whole panel box: an equal-aspect plot may be much narrower than its title */
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"14\" text-anchor=\"middle\">",
                left + 0.5 * w, top + 18.0);
        gfio_svg_puttext(f, title);
        fputs("</text>\n", f);
    }
    if (xlabel) {
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"12\" text-anchor=\"middle\">",
                s->px + 0.5 * s->pw, s->py + s->ph + 36.0);
        gfio_svg_puttext(f, xlabel);
        fputs("</text>\n", f);
    }
    if (ylabel) {
        double X = left + 14.0, Y = s->py + 0.5 * s->ph;
        fprintf(f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"12\" text-anchor=\"middle\" "
                   "transform=\"rotate(-90 %.2f %.2f)\">", X, Y, X, Y);
        gfio_svg_puttext(f, ylabel);
        fputs("</text>\n", f);
    }
}

/* open + one full-size panel */
GFIO_FN void gfio_svg_begin(gfio_svg *s, FILE *f, double width_px, double height_px, double xmin,
                            double xmax, double ymin, double ymax, int equal_aspect,
                            const char *title, const char *xlabel, const char *ylabel) {
    gfio_svg_open(s, f, width_px, height_px);
    gfio_svg_axes(s, 0.0, 0.0, width_px, height_px, xmin, xmax, ymin, ymax, equal_aspect, title,
                  xlabel, ylabel);
}

/* The stroke-dasharray attribute of a line style: 0 solid, 1 dashed, 2 dotted. */
GFIO_FN const char *gfio__dash(int dashed) {
    return dashed == 2 ? " stroke-dasharray=\"2,3\"" : dashed ? " stroke-dasharray=\"6,4\"" : "";
}

/* A polyline through n points; non-finite points break it. dashed: 0 solid, 1 dashed, 2 dotted. */
GFIO_FN void gfio_svg_polyline(gfio_svg *s, int n, const double *x, const double *y,
                               const char *color, double width_px, int dashed) {
    int i, open = 0;
    for (i = 0; i < n; i++) {
        if (!gfio_isfinite(x[i]) || !gfio_isfinite(y[i])) {
            if (open) fputs("\"/>\n", s->f);
            open = 0;
            continue;
        }
        if (!open) {
            fprintf(s->f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\"%s points=\"",
                    color, width_px, gfio__dash(dashed));
            open = 1;
        }
        fprintf(s->f, "%.2f,%.2f ", gfio_svg_X(s, x[i]), gfio_svg_Y(s, y[i]));
    }
    if (open) fputs("\"/>\n", s->f);
}

/* The same with a stride, for interleaved or strided arrays. */
GFIO_FN void gfio_svg_polyline_strided(gfio_svg *s, int n, const double *x, const double *y,
                                       int stride, const char *color, double width_px) {
    int i, open = 0;
    for (i = 0; i < n; i++) {
        double X = x[(size_t)i * (size_t)stride], Y = y[(size_t)i * (size_t)stride];
        if (!gfio_isfinite(X) || !gfio_isfinite(Y)) {
            if (open) fputs("\"/>\n", s->f);
            open = 0;
            continue;
        }
        if (!open) {
            fprintf(s->f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\" points=\"",
                    color, width_px);
            open = 1;
        }
        fprintf(s->f, "%.2f,%.2f ", gfio_svg_X(s, X), gfio_svg_Y(s, Y));
    }
    if (open) fputs("\"/>\n", s->f);
}

GFIO_FN void gfio_svg_segment(gfio_svg *s, double xa, double ya, double xb, double yb,
                              const char *color, double width_px) {
    if (!gfio_isfinite(xa + ya + xb + yb)) return;
    fprintf(s->f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                  "stroke-width=\"%.2f\"/>\n",
            gfio_svg_X(s, xa), gfio_svg_Y(s, ya), gfio_svg_X(s, xb), gfio_svg_Y(s, yb), color,
            width_px);
}

/* An arrow from (x, y) to (x+dx, y+dy), data units. */
GFIO_FN void gfio_svg_arrow(gfio_svg *s, double x, double y, double dx, double dy,
                            const char *color, double width_px) {
    double X0 = gfio_svg_X(s, x), Y0 = gfio_svg_Y(s, y);
    double X1 = gfio_svg_X(s, x + dx), Y1 = gfio_svg_Y(s, y + dy);
    double ux = X1 - X0, uy = Y1 - Y0, L = ux * ux + uy * uy, hx, hy;
    if (!gfio_isfinite(X0 + Y0 + X1 + Y1) || !(L > 0.0)) return;
    L = 0.0;
    { /* unit direction without <math.h>: Newton sqrt */
        double q = ux * ux + uy * uy, r = q > 1.0 ? q : 1.0;
        int k;
        for (k = 0; k < 60; k++) r = 0.5 * (r + q / r);
        L = r;
    }
    ux /= L;
    uy /= L;
    hx = L < 12.0 ? 0.35 * L : 4.0;
    hy = 0.5 * hx;
    fprintf(s->f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                  "stroke-width=\"%.2f\"/><polygon fill=\"%s\" points=\"%.2f,%.2f %.2f,%.2f "
                  "%.2f,%.2f\"/>\n",
            X0, Y0, X1, Y1, color, width_px, color, X1, Y1, X1 - hx * ux - hy * uy,
            Y1 - hx * uy + hy * ux, X1 - hx * ux + hy * uy, Y1 - hx * uy - hy * ux);
}

GFIO_FN void gfio_svg_points(gfio_svg *s, int n, const double *x, const double *y,
                             double radius_px, const char *color) {
    int i;
    for (i = 0; i < n; i++) {
        if (!gfio_isfinite(x[i]) || !gfio_isfinite(y[i])) continue;
        fprintf(s->f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n",
                gfio_svg_X(s, x[i]), gfio_svg_Y(s, y[i]), radius_px, color);
    }
}

GFIO_FN void gfio_svg_text(gfio_svg *s, double x, double y, const char *text, double size_px,
                           const char *color) {
    if (!gfio_isfinite(x + y)) return;
    fprintf(s->f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.1f\" fill=\"%s\">",
            gfio_svg_X(s, x), gfio_svg_Y(s, y), size_px, color);
    gfio_svg_puttext(s->f, text);
    fputs("</text>\n", s->f);
}

/* The next legend entry of the current panel (top right, inside the frame). */
GFIO_FN void gfio_svg_legend(gfio_svg *s, const char *label, const char *color, int dashed) {
    double X = s->px + s->pw - 150.0, Y = s->py + 16.0 + 16.0 * s->nlegend++;
    fprintf(s->f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                  "stroke-width=\"2\"%s/><text x=\"%.2f\" y=\"%.2f\" font-size=\"11\">",
            X, Y - 4.0, X + 24.0, Y - 4.0, color, gfio__dash(dashed),
            X + 30.0, Y);
    gfio_svg_puttext(s->f, label);
    fputs("</text>\n", s->f);
}

GFIO_FN void gfio_svg_close(gfio_svg *s) { fputs("</svg>\n", s->f); }

/* A qualitative colour for series k. */
GFIO_FN const char *gfio_color(int k) {
    static const char *const c[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#17becf"};
    return c[(k % 8 + 8) % 8];
}

/* A sequential colour for u in [0, 1] (clamped): dark blue -> teal -> green -> orange, by linear
   interpolation between five stops (light enough ends are left out, so every value shows on
   white). out gets "#rrggbb". For curves ordered by a parameter such as time. */
GFIO_FN void gfio_color_ramp(double u, char out[8]) {
    static const double st[5][3] = {{0.16, 0.09, 0.52}, {0.13, 0.40, 0.67}, {0.10, 0.60, 0.52},
                                    {0.45, 0.72, 0.20}, {0.93, 0.52, 0.10}};
    double a, rgb[3];
    int i, c;
    if (!(u > 0.0)) u = 0.0;
    if (u > 1.0) u = 1.0;
    i = (int)(u * 4.0);
    if (i > 3) i = 3;
    a = u * 4.0 - i;
    for (c = 0; c < 3; c++) rgb[c] = (1.0 - a) * st[i][c] + a * st[i + 1][c];
    snprintf(out, 8, "#%02x%02x%02x", (unsigned)(255.0 * rgb[0] + 0.5),
             (unsigned)(255.0 * rgb[1] + 0.5), (unsigned)(255.0 * rgb[2] + 0.5));
}

/* A vertical colour bar of gfio_color_ramp for the values [lo, hi] at the right edge inside the
   current panel, below its legend entries, with the two end values and a label (e.g. "t (s)"). */
GFIO_FN void gfio_svg_colorbar(gfio_svg *s, double lo, double hi, const char *label) {
    double X = s->px + s->pw - 40.0, Y0 = s->py + 16.0 * s->nlegend + 28.0, H = 160.0;
    char col[8];
    int k;
    for (k = 0; k < 32; k++) { /* top = hi */
        gfio_color_ramp(1.0 - (k + 0.5) / 32.0, col);
        fprintf(s->f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"14\" height=\"%.2f\" fill=\"%s\"/>\n", X,
                Y0 + H * k / 32.0, H / 32.0 + 0.3, col);
    }
    fprintf(s->f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"14\" height=\"%.2f\" fill=\"none\" "
                  "stroke=\"black\"/>\n", X, Y0, H);
    fprintf(s->f, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"end\">%.3g</text>\n"
                  "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"end\">%.3g</text>\n"
                  "<text x=\"%.2f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"middle\">",
            X - 4.0, Y0 + 9.0, hi, X - 4.0, Y0 + H, lo, X + 7.0, Y0 - 6.0);
    gfio_svg_puttext(s->f, label);
    fputs("</text>\n", s->f);
}

/* ---------------------------------------------------------------------------------------------
   Legacy VTK (ASCII UNSTRUCTURED_GRID), z = 0
   ------------------------------------------------------------------------------------------ */
typedef struct gfio_vtk {
    FILE *f;
    int npoints, ncells;
    int point_data, cell_data; /* section headers written */
} gfio_vtk;

/* VTK cell types */
#define GFIO_VTK_VERTEX 1
#define GFIO_VTK_LINE 3
#define GFIO_VTK_QUAD 9

GFIO_FN void gfio_vtk_real(FILE *f, double v) { fprintf(f, "%.17g", gfio_isfinite(v) ? v : 0.0); }

/* Header and points. */
GFIO_FN void gfio_vtk_begin(gfio_vtk *v, FILE *f, const char *title, int npoints, const double *x,
                            const double *y) {
    int i;
    memset(v, 0, sizeof *v);
    v->f = f;
    v->npoints = npoints;
    fprintf(f, "# vtk DataFile Version 3.0\n%s\nASCII\nDATASET UNSTRUCTURED_GRID\n", title);
    fprintf(f, "POINTS %d double\n", npoints);
    for (i = 0; i < npoints; i++) {
        gfio_vtk_real(f, x[i]);
        fputc(' ', f);
        gfio_vtk_real(f, y[i]);
        fputs(" 0\n", f);
    }
}

/* ncells cells of nv vertices each (conn has ncells*nv point indices), all of one VTK type. */
GFIO_FN void gfio_vtk_cells(gfio_vtk *v, int ncells, int nv, const int *conn, int vtk_type) {
    int c, k;
    v->ncells = ncells;
    fprintf(v->f, "CELLS %d %d\n", ncells, ncells * (nv + 1));
    for (c = 0; c < ncells; c++) {
        fprintf(v->f, "%d", nv);
        for (k = 0; k < nv; k++) fprintf(v->f, " %d", conn[(size_t)c * (size_t)nv + (size_t)k]);
        fputc('\n', v->f);
    }
    fprintf(v->f, "CELL_TYPES %d\n", ncells);
    for (c = 0; c < ncells; c++) fprintf(v->f, "%d\n", vtk_type);
}

GFIO_FN void gfio_vtk_point_scalars(gfio_vtk *v, const char *name, const double *val) {
    int i;
    if (!v->point_data) fprintf(v->f, "POINT_DATA %d\n", v->npoints);
    v->point_data = 1;
    fprintf(v->f, "SCALARS %s double 1\nLOOKUP_TABLE default\n", name);
    for (i = 0; i < v->npoints; i++) {
        gfio_vtk_real(v->f, val[i]);
        fputc('\n', v->f);
    }
}

GFIO_FN void gfio_vtk_point_vectors(gfio_vtk *v, const char *name, const double *vx,
                                    const double *vy) {
    int i;
    if (!v->point_data) fprintf(v->f, "POINT_DATA %d\n", v->npoints);
    v->point_data = 1;
    fprintf(v->f, "VECTORS %s double\n", name);
    for (i = 0; i < v->npoints; i++) {
        gfio_vtk_real(v->f, vx[i]);
        fputc(' ', v->f);
        gfio_vtk_real(v->f, vy[i]);
        fputs(" 0\n", v->f);
    }
}

/* Cell data must come after all point data (legacy VTK sections). */
GFIO_FN void gfio_vtk_cell_scalars(gfio_vtk *v, const char *name, const double *val) {
    int i;
    if (!v->cell_data) fprintf(v->f, "CELL_DATA %d\n", v->ncells);
    v->cell_data = 1;
    fprintf(v->f, "SCALARS %s double 1\nLOOKUP_TABLE default\n", name);
    for (i = 0; i < v->ncells; i++) {
        gfio_vtk_real(v->f, val[i]);
        fputc('\n', v->f);
    }
}

/* ---- additions by other examples go below this line (append only) ---- */

/* ---------------------------------------------------------------------------------------------
   Benchmarks (bench/<name>.c): a finer processor clock, repeat-until-stable medians, flags
   ------------------------------------------------------------------------------------------ */

/* Processor time of this process (s). clock_gettime(CLOCK_PROCESS_CPUTIME_ID) (ns resolution,
   monotonic for this process) where <time.h> declares it, i.e. when the program defines
   _POSIX_C_SOURCE >= 199309L or _GNU_SOURCE before its first include; clock() otherwise (as
   gfio_seconds). Processor time, not wall time: the benches are single-threaded and the machine
   may be shared. */
GFIO_FN double gfio_cpu_seconds(void) {
#if defined(CLOCK_PROCESS_CPUTIME_ID)
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) == 0)
        return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
    return gfio_seconds();
}

/* Repetitions of one measurement: take samples while gfio_reps_more (at least min_reps, at most
   max_reps <= GFIO_REPS_MAX, and no new one once budget_s seconds are spent), then the median. */
#define GFIO_REPS_MAX 64
typedef struct gfio_reps {
    double t[GFIO_REPS_MAX]; /* seconds per call of each sample */
    int n, min_reps, max_reps;
    double budget, spent;    /* seconds: the budget and what the samples took in all */
} gfio_reps;

GFIO_FN void gfio_reps_init(gfio_reps *r, int min_reps, int max_reps, double budget_s) {
    memset(r, 0, sizeof *r);
    r->max_reps = max_reps < 1 ? 1 : max_reps > GFIO_REPS_MAX ? GFIO_REPS_MAX : max_reps;
    r->min_reps = min_reps < 1 ? 1 : min_reps > r->max_reps ? r->max_reps : min_reps;
    r->budget = budget_s;
}

GFIO_FN int gfio_reps_more(const gfio_reps *r) {
    return r->n < r->min_reps || (r->n < r->max_reps && r->spent < r->budget);
}

/* One sample: total seconds of `calls` calls (the sample stores the time per call). */
GFIO_FN void gfio_reps_add_n(gfio_reps *r, double total_s, long calls) {
    if (r->n >= GFIO_REPS_MAX) return;
    r->t[r->n++] = total_s / (double)(calls > 0 ? calls : 1);
    r->spent += total_s;
}
GFIO_FN void gfio_reps_add(gfio_reps *r, double seconds) { gfio_reps_add_n(r, seconds, 1); }

/* Median seconds per call of the samples so far (0 when none); the samples keep their order. */
GFIO_FN double gfio_reps_median(const gfio_reps *r) {
    double v[GFIO_REPS_MAX];
    if (r->n <= 0) return 0.0;
    memcpy(v, r->t, sizeof(double) * (size_t)r->n);
    return gfio_median(v, r->n);
}

/* Median processor seconds per call of fn(user) (fn returns 0 on success; -1 here when a call
   fails). Calls are batched so that one sample lasts >= min_sample_s (clock resolution and
   noise of tiny runs): the batch doubles from 1 until it does; that calibration counts as the
   first sample only when one call already lasts long enough. */
GFIO_FN double gfio_time_calls(int (*fn)(void *user), void *user, double min_sample_s,
                               gfio_reps *r) {
    long batch = 1, k;
    for (;;) {
        double t0 = gfio_cpu_seconds(), dt;
        for (k = 0; k < batch; k++)
            if (fn(user)) return -1.0;
        dt = gfio_cpu_seconds() - t0;
        if (dt >= min_sample_s && batch == 1) gfio_reps_add(r, dt);
        if (dt >= min_sample_s || batch >= (1L << 20)) break;
        batch *= 2;
    }
    while (gfio_reps_more(r)) {
        double t0 = gfio_cpu_seconds();
        for (k = 0; k < batch; k++)
            if (fn(user)) return -1.0;
        gfio_reps_add_n(r, gfio_cpu_seconds() - t0, batch);
    }
    return gfio_reps_median(r);
}

/* --flag without a value (a switch): 1 and *out = 1 when argv[i] is it, else 0. */
GFIO_FN int gfio_arg_flag(char **argv, int i, const char *flag, int *out) {
    if (!gfio_is(argv[i], flag)) return 0;
    *out = 1;
    return 1;
}

/* The end of an argument loop when no flag matched argv[i]: --help/-h prints `usage` to stdout
   and gives exit status 0; anything else is an error on stderr, exit status 2. */
GFIO_FN int gfio_arg_other(const char *arg, const char *usage) {
    if (gfio_is(arg, "--help") || gfio_is(arg, "-h")) {
        fputs(usage, stdout);
        return 0;
    }
    fprintf(stderr, "error: unknown argument '%s' (see --help)\n", arg);
    return 2;
}

/* A log-log panel of work-precision series. Series k: n points (x[i], y[i]) in data units
   (values <= 0 or non-finite are left out); drawn as log10(x), log10(y) with markers, solid or
   dashed, labelled in a legend at a corner (0 top right, 1 top left, 2 bottom left, 3 bottom
   right) sized to the longest label. The axes are the log10 values (so "-3" is 1e-3). */
#include <math.h>
typedef struct gfio_series {
    int n;
    const double *x, *y;
    const char *label;
    int dashed;
    int color; /* gfio_color(color - 1); 0: gfio_color(series index) */
} gfio_series;

/* Draws the panel at (left, top, w, h) px of an open gfio_svg (see gfio_svg_axes). */
GFIO_FN void gfio_svg_loglog(gfio_svg *s, double left, double top, double w, double h, int ns,
                             const gfio_series *sr, int legend_corner, const char *title,
                             const char *xlabel, const char *ylabel) {
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0, lw = 0, lx, ly;
    int k, i, any = 0, nl = 0;
    for (k = 0; k < ns; k++)
        for (i = 0; i < sr[k].n; i++) {
            double x = sr[k].x[i], y = sr[k].y[i];
            if (!(x > 0) || !(y > 0) || !gfio_isfinite(x) || !gfio_isfinite(y)) continue;
            x = log10(x);
            y = log10(y);
            if (!any || x < x0) x0 = x;
            if (!any || x > x1) x1 = x;
            if (!any || y < y0) y0 = y;
            if (!any || y > y1) y1 = y;
            any = 1;
        }
    if (!any) {
        x0 = y0 = 0;
        x1 = y1 = 1;
    }
    gfio_svg_axes(s, left, top, w, h, x0 - 0.05 * (x1 - x0) - 0.05, x1 + 0.05 * (x1 - x0) + 0.05,
                  y0 - 0.05 * (y1 - y0) - 0.1, y1 + 0.05 * (y1 - y0) + 0.1, 0, title, xlabel, ylabel);
    for (k = 0; k < ns; k++) {
        double X[256], Y[256];
        int m = 0;
        for (i = 0; i < sr[k].n && m < 256; i++) {
            double x = sr[k].x[i], y = sr[k].y[i];
            if (!(x > 0) || !(y > 0) || !gfio_isfinite(x) || !gfio_isfinite(y)) continue;
            X[m] = log10(x);
            Y[m++] = log10(y);
        }
        gfio_svg_polyline(s, m, X, Y, gfio_color(sr[k].color ? sr[k].color - 1 : k), 2.0, sr[k].dashed);
        gfio_svg_points(s, m, X, Y, 3.0, gfio_color(sr[k].color ? sr[k].color - 1 : k));
        if (sr[k].label && 6.2 * (double)strlen(sr[k].label) > lw) lw = 6.2 * (double)strlen(sr[k].label);
        if (sr[k].label) nl++;
    }
    lw += 36.0;
    lx = (legend_corner == 1 || legend_corner == 2) ? s->px + 8.0 : s->px + s->pw - lw;
    ly = (legend_corner >= 2) ? s->py + s->ph - 16.0 * nl - 4.0 : s->py + 4.0;
    fprintf(s->f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"white\" "
                  "fill-opacity=\"0.85\" stroke=\"#cccccc\"/>\n",
            lx - 4.0, ly, lw, 16.0 * nl + 4.0);
    for (k = 0, i = 0; k < ns; k++) {
        double Yl;
        if (!sr[k].label) continue;
        Yl = ly + 16.0 * ++i;
        fprintf(s->f, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                      "stroke-width=\"2\"%s/><text x=\"%.2f\" y=\"%.2f\" font-size=\"11\">",
                lx, Yl - 4.0, lx + 24.0, Yl - 4.0, gfio_color(sr[k].color ? sr[k].color - 1 : k),
                sr[k].dashed ? " stroke-dasharray=\"6,4\"" : "", lx + 30.0, Yl);
        gfio_svg_puttext(s->f, sr[k].label);
        fputs("</text>\n", s->f);
    }
}

/* Instructions executed by a shell command line under valgrind --tool=callgrind (callgrind's
   "summary:" total, libraries included), or -1 when valgrind is missing or the run fails. The
   callgrind output goes to tmp_path and is removed. For noise-free costs: the difference of two
   runs doing k and 1 units of work, divided by k - 1, cancels the process start-up. */
GFIO_FN double gfio_callgrind(const char *command, const char *tmp_path) {
    char cmd[4096], line[256];
    FILE *f;
    double v = -1.0;
    if ((size_t)snprintf(cmd, sizeof cmd,
                         "valgrind --tool=callgrind --callgrind-out-file=%s %s > /dev/null 2>&1",
                         tmp_path, command) >= sizeof cmd)
        return -1.0;
    if (system(cmd) != 0) {
        remove(tmp_path);
        return -1.0;
    }
    f = fopen(tmp_path, "r");
    if (!f) return -1.0;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "summary:", 8) == 0) v = atof(line + 8);
    fclose(f);
    remove(tmp_path);
    return v;
}

#endif /* GF_IO_H */
