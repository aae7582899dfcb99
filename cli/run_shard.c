/* A batch's shards, their records and what the merge reads back (see
 * run.h). A shard writes only its recordings' folders and its own record,
 * so that shards run at once on a shared file system; the merge makes
 * summary.csv and index.html with the same code as a batch run at once
 * (run_summary.c), from the same folders, hence the same bytes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "glissando/output.h"
#include "run.h"

/* A whole number of text (digits only, no sign, no blanks), at most max;
 * 0 if it is one. */
static int whole(const char *text, unsigned long max, unsigned long *out)
{
    if (!text || !*text || strspn(text, "0123456789") != strlen(text) ||
        strlen(text) > 12)
        return -1;
    const unsigned long long v = strtoull(text, NULL, 10);
    if (v > max)
        return -1;
    *out = (unsigned long)v;
    return 0;
}

int run_shard_parse(const char *text, run_shard *sh)
{
    const char *slash = strchr(text, '/');
    char a[32];
    unsigned long i = 0, n = 0;
    if (slash && (size_t)(slash - text) < sizeof a) {
        memcpy(a, text, (size_t)(slash - text));
        a[slash - text] = '\0';
        if (whole(a, RUN_SHARDS_MAX, &i) == 0 &&
            whole(slash + 1, RUN_SHARDS_MAX, &n) == 0 && n >= 1 && i >= 1 &&
            i <= n) {
            sh->i = i;
            sh->n = n;
            return 0;
        }
    }
    cli_error("--shard '%s': give I/N, the I-th of N parts with 1 <= I <= N "
              "<= %lu (say 2/4)", text, RUN_SHARDS_MAX);
    return -1;
}

int run_shard_from_slurm(run_shard *sh)
{
    const char *id = getenv("SLURM_ARRAY_TASK_ID");
    if (!id)
        return 0;
    const char *min = getenv("SLURM_ARRAY_TASK_MIN"),
               *max = getenv("SLURM_ARRAY_TASK_MAX"),
               *count = getenv("SLURM_ARRAY_TASK_COUNT"),
               *step = getenv("SLURM_ARRAY_TASK_STEP");
    unsigned long vid, vmin, vmax = 0, vcount = 0, vstep = 1;
    const int ok = whole(id, ULONG_MAX / 2, &vid) == 0 &&
                   whole(min, ULONG_MAX / 2, &vmin) == 0 &&
                   (max || count) &&
                   (!max || whole(max, ULONG_MAX / 2, &vmax) == 0) &&
                   (!count || whole(count, RUN_SHARDS_MAX, &vcount) == 0) &&
                   (!step || whole(step, ULONG_MAX / 2, &vstep) == 0);
    const unsigned long n = ok && max && vmax >= vmin ? vmax - vmin + 1 : vcount;
    if (!ok || vstep != 1 || n < 1 || n > RUN_SHARDS_MAX ||
        (count && max && vcount != n) || vid < vmin || vid - vmin + 1 > n) {
        cli_error("run: in a Slurm array task (SLURM_ARRAY_TASK_ID=%s, _MIN=%s, "
                  "_MAX=%s, _COUNT=%s, _STEP=%s) that is not one of a range "
                  "without gaps: submit with --array=1-N, or give --shard I/N",
                  id, min ? min : "unset", max ? max : "unset",
                  count ? count : "unset", step ? step : "unset");
        return -1;
    }
    sh->i = vid - vmin + 1;
    sh->n = n;
    cli_warn(GLS_WARNING_SHARD, sh->i, sh->n, id, vmin, vmin + n - 1);
    return 1;
}

/* splitmix64's finaliser: every bit of z moves about half of the result's. */
static uint64_t mix(uint64_t z)
{
    z += 0x9e3779b97f4a7c15u;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

unsigned long run_shard_of(const char *input, unsigned long n)
{
    /* The recording's name: its file name, and for an image sequence's
     * pattern (frames/f_%04d.png) its folder's too, which tells the
     * sequences apart. */
    const char *key = strrchr(input, '/');
    key = key ? key + 1 : input;
    if (strpbrk(key, "%*?") && key != input) {
        const char *k = key - 1;
        while (k > input && k[-1] != '/')
            k--;
        key = k;
    }
    uint64_t h = 0xcbf29ce484222325u; /* FNV-1a, 64 bits */
    for (const unsigned char *p = (const unsigned char *)key; *p; p++)
        h = (h ^ *p) * 0x100000001b3u;
    /* Rendezvous (highest random weight) hashing: each shard's weight
     * depends on the name and the shard alone, so a recording moves only
     * when N changes, and then only to a new shard. */
    unsigned long best = 1;
    uint64_t top = 0;
    for (unsigned long k = 1; k <= n; k++) {
        const uint64_t w = mix(h ^ mix((uint64_t)k));
        if (k == 1 || w > top) {
            top = w;
            best = k;
        }
    }
    return best;
}

int run_shard_record_name(const char *name)
{
    unsigned long i, n;
    char tail[8];
    return sscanf(name, "shard-%lu-of-%lu%7s", &i, &n, tail) == 3 &&
           strcmp(tail, ".txt") == 0 && name[6] >= '0' && name[6] <= '9';
}

/* One field of an item line: '\\', tab and line breaks escaped. */
static void put_field(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '\\': fputs("\\\\", fp); break;
        case '\t': fputs("\\t", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\r': fputs("\\r", fp); break;
        default: fputc(*s, fp);
        }
    }
}

/* The next tab-separated field of *p, unescaped in place; NULL at the
 * end of the line. */
static char *take_field(char **p)
{
    if (!*p)
        return NULL;
    char *start = *p, *w = *p, *r = *p;
    for (; *r && *r != '\t'; r++) {
        if (*r == '\\' && r[1]) {
            r++;
            *w++ = *r == 't' ? '\t' : *r == 'n' ? '\n' : *r == 'r' ? '\r' : *r;
        } else {
            *w++ = *r;
        }
    }
    *p = *r ? r + 1 : NULL;
    *w = '\0';
    return start;
}

int run_shard_record_write(const char *out, const run_shard *sh,
                           const run_item *items, size_t n, const char *log)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/shard-%lu-of-%lu.txt", out, sh->i, sh->n);
    char *old = cli_read_text(path);
    gls_output o;
    gls_diag diag;
    gls_diag_clear(&diag);
    gls_status st = gls_output_open(&o, path, &diag);
    if (st == GLS_OK) {
        fprintf(o.fp, "# glissando run: shard %lu of %lu of a batch of %zu inputs; "
                      "'glissando run --merge DIR' makes summary.csv, index.html "
                      "and run.log from the recordings' folders\nshard=%lu/%lu\n"
                      "inputs=%zu\n", sh->i, sh->n, n, sh->i, sh->n, n);
        for (size_t k = 0; k < n; k++) {
            fprintf(o.fp, "item=%lu\t%s\t", items[k].shard,
                    pipeline_kind_name(items[k].in.kind));
            put_field(o.fp, items[k].name);
            fputc('\t', o.fp);
            put_field(o.fp, items[k].input);
            fputc('\t', o.fp);
            put_field(o.fp, items[k].stamp ? items[k].stamp : "");
            fputc('\n', o.fp);
        }
        /* The earlier attempts' log lines, then this one's. */
        for (char *line = old, *next; line && *line; line = next) {
            next = strchr(line, '\n');
            if (next)
                *next++ = '\0';
            if (strncmp(line, "log=", 4) == 0)
                fprintf(o.fp, "%s\n", line);
        }
        for (const char *line = log; line && *line;) {
            const size_t len = strcspn(line, "\n");
            fprintf(o.fp, "log=%.*s\n", (int)len, line);
            line += len + (line[len] == '\n');
        }
        st = gls_output_commit(&o, &diag);
    }
    free(old);
    if (st != GLS_OK) {
        cli_diag_error(st, &diag, NULL);
        return CLI_DATA;
    }
    return CLI_OK;
}

void run_items_free(run_item *items, size_t n)
{
    for (size_t i = 0; items && i < n; i++) {
        free(items[i].input);
        free(items[i].side);
        free(items[i].masks);
        free(items[i].name);
        free(items[i].stamp);
    }
    free(items);
}

/* One record read: its shard and items (stamps included). */
typedef struct {
    run_shard sh;
    run_item *items;
    size_t n;
    char *log; /* its log lines, "log=" taken off */
} record;

static int by_shard(const void *a, const void *b)
{
    const record *x = a, *y = b;
    return x->sh.i < y->sh.i ? -1 : x->sh.i > y->sh.i;
}

static int record_read(const char *path, record *r)
{
    memset(r, 0, sizeof *r);
    char *text = cli_read_text(path);
    if (!text) {
        cli_error("run --merge: %s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 0, declared = 0, loglen = 0;
    int rc = 0, have_shard = 0, have_inputs = 0;
    size_t no = 0;
    for (char *line = text, *next; rc == 0 && line && *line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        no++;
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (strncmp(line, "shard=", 6) == 0) {
            have_shard = sscanf(line + 6, "%lu/%lu", &r->sh.i, &r->sh.n) == 2 &&
                         r->sh.i >= 1 && r->sh.i <= r->sh.n;
            rc = have_shard ? 0 : -1;
        } else if (strncmp(line, "inputs=", 7) == 0) {
            have_inputs = sscanf(line + 7, "%zu", &declared) == 1;
            rc = have_inputs ? 0 : -1;
        } else if (strncmp(line, "item=", 5) == 0) {
            if (r->n == cap) {
                cap = cap ? 2 * cap : 64;
                run_item *t = realloc(r->items, cap * sizeof *t);
                if (!t) {
                    rc = -1;
                    break;
                }
                r->items = t;
            }
            char *p = line + 5;
            const char *shard = take_field(&p), *kind = take_field(&p),
                       *name = take_field(&p), *input = take_field(&p),
                       *stamp = take_field(&p);
            unsigned long k;
            if (!stamp || p || whole(shard, RUN_SHARDS_MAX, &k) != 0 || !*name) {
                rc = -1;
                break;
            }
            run_item *it = &r->items[r->n];
            memset(it, 0, sizeof *it);
            it->shard = k;
            it->in.kind = PIPELINE_VIDEO;
            for (int c = PIPELINE_VIDEO; c <= PIPELINE_CONTOURS; c++)
                if (strcmp(kind, pipeline_kind_name((pipeline_kind)c)) == 0)
                    it->in.kind = (pipeline_kind)c;
            it->name = strdup(name);
            it->input = strdup(input);
            it->stamp = *stamp ? strdup(stamp) : NULL;
            r->n++;
            if (!it->name || !it->input || (*stamp && !it->stamp)) {
                rc = -1;
                break;
            }
            it->in.input = it->input;
        } else if (strncmp(line, "log=", 4) == 0) {
            /* Collected below, in the text's own place: the log lines
             * come last, so they are moved to its start. */
            const size_t len = strlen(line + 4);
            memmove(text + loglen, line + 4, len);
            text[loglen + len] = '\n';
            loglen += len + 1;
        } else {
            rc = -1;
        }
    }
    if (rc == 0 && (!have_shard || !have_inputs || declared != r->n))
        rc = -1;
    if (rc != 0) {
        cli_error("run --merge: %s:%zu: not a shard record glissando run "
                  "--shard wrote (cut short or edited?): run that shard again",
                  path, no);
        run_items_free(r->items, r->n);
        r->items = NULL;
        r->n = 0;
        free(text);
        return -1;
    }
    text[loglen] = '\0';
    r->log = text;
    return 0;
}

int run_shard_records_read(const char *out, run_item **items, size_t *n,
                           unsigned long *nshards, char **log)
{
    *items = NULL;
    *n = 0;
    *log = NULL;
    DIR *d = opendir(out);
    if (!d) {
        cli_error("run --merge: %s: %s", out, strerror(errno));
        return -1;
    }
    record *recs = NULL;
    size_t nrec = 0, cap = 0;
    int rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(d)) != NULL) {
        if (!run_shard_record_name(e->d_name))
            continue;
        if (nrec == cap) {
            cap = cap ? 2 * cap : 16;
            record *t = realloc(recs, cap * sizeof *t);
            if (!t) {
                cli_error("run --merge: out of memory");
                rc = -1;
                break;
            }
            recs = t;
        }
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", out, e->d_name);
        if (record_read(path, &recs[nrec]) != 0)
            rc = -1;
        else
            nrec++;
    }
    closedir(d);
    if (rc == 0 && nrec == 0)
        rc = 1;
    if (rc == 0)
        qsort(recs, nrec, sizeof *recs, by_shard);
    /* One sharding of one batch: the same shard count, and the same items
     * (names, inputs, kinds, shards) in the same order in every record. */
    for (size_t r = 1; rc == 0 && r < nrec; r++) {
        if (recs[r].sh.n != recs[0].sh.n) {
            cli_error("run --merge: %s holds records of %lu and of %lu shards "
                      "(shard-%lu-of-%lu.txt, shard-%lu-of-%lu.txt): merge one "
                      "sharding, remove the other's records", out, recs[0].sh.n,
                      recs[r].sh.n, recs[0].sh.i, recs[0].sh.n, recs[r].sh.i,
                      recs[r].sh.n);
            rc = -1;
            break;
        }
        int same = recs[r].n == recs[0].n;
        for (size_t k = 0; same && k < recs[0].n; k++) {
            const run_item *a = &recs[0].items[k], *b = &recs[r].items[k];
            same = strcmp(a->name, b->name) == 0 && strcmp(a->input, b->input) == 0 &&
                   a->in.kind == b->in.kind && a->shard == b->shard;
        }
        if (!same) {
            cli_error("run --merge: shard-%lu-of-%lu.txt and shard-%lu-of-%lu.txt "
                      "in %s are of different batches (%zu and %zu inputs): run "
                      "every shard with the same inputs, or remove the stale "
                      "record", recs[0].sh.i, recs[0].sh.n, recs[r].sh.i,
                      recs[r].sh.n, out, recs[0].n, recs[r].n);
            rc = -1;
        }
    }
    if (rc == 0) {
        /* The first record's items; each stamp from its own shard's record
         * (what that shard worked on), where there is one. */
        *items = recs[0].items;
        *n = recs[0].n;
        recs[0].items = NULL;
        for (size_t r = 1; r < nrec; r++)
            for (size_t k = 0; k < *n; k++)
                if ((*items)[k].shard == recs[r].sh.i) {
                    free((*items)[k].stamp);
                    (*items)[k].stamp = recs[r].items[k].stamp;
                    recs[r].items[k].stamp = NULL;
                }
        *nshards = recs[0].sh.n;
        size_t len = 0;
        for (size_t r = 0; r < nrec; r++)
            len += strlen(recs[r].log);
        *log = malloc(len + 1);
        if (*log) {
            (*log)[0] = '\0';
            for (size_t r = 0; r < nrec; r++)
                strcat(*log, recs[r].log);
        } else {
            cli_error("run --merge: out of memory");
            run_items_free(*items, *n);
            *items = NULL;
            *n = 0;
            rc = -1;
        }
    }
    for (size_t r = 0; r < nrec; r++) {
        run_items_free(recs[r].items, recs[r].n);
        free(recs[r].log);
    }
    free(recs);
    return rc;
}
