/* Warnings as data (glissando/warning.h): the table is whole (every code
 * a name of its own, a severity and a format), a list keeps what was
 * added in order with its span, truncates, refuses bad arguments, and its
 * JSON holds each warning's fields. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "glissando/warning.h"
#include "testutil.h"

static void test_table(void)
{
    int whole = 1, unique = 1;
    for (int c = 0; c < GLS_WARNING_COUNT; c++) {
        const char *name = gls_warning_name((gls_warning_code)c);
        whole &= name && name[0] && gls_warning_format((gls_warning_code)c) != NULL;
        for (int d = 0; name && d < c; d++)
            unique &= strcmp(name, gls_warning_name((gls_warning_code)d)) != 0;
    }
    CHECK(whole, "every one of the %d codes has a name and a format", GLS_WARNING_COUNT);
    CHECK(unique, "no two codes share a name");
    CHECK(gls_warning_name(GLS_WARNING_COUNT) == NULL &&
              gls_warning_format((gls_warning_code)-1) == NULL,
          "a code outside the table has no name or format");
    CHECK(strcmp(gls_warning_severity_name(gls_warning_severity_of(GLS_WARNING_PS_SCALE)),
                 "note") == 0 &&
              strcmp(gls_warning_severity_name(
                         gls_warning_severity_of(GLS_WARNING_LOW_CONTRAST)),
                     "warning") == 0,
          "a note is a note, a warning a warning");
}

static void test_list(void)
{
    gls_warning_list *l = gls_warning_list_alloc();
    CHECK(l && gls_warning_list_count(l) == 0, "a new list is empty");
    CHECK(gls_warning_list_add(l, GLS_WARNING_FEW_SEGMENTED, NAN, NAN, (size_t)3,
                               (size_t)40) == GLS_OK,
          "add a warning");
    CHECK(gls_warning_list_add(l, GLS_WARNING_TEST, 0.25, 0.5, "rec.csv", 0.25,
                               0.5) == GLS_OK,
          "add one over a span");
    CHECK(gls_warning_list_add_message(l, GLS_WARNING_JITTER, NAN, NAN, "as said") ==
              GLS_OK,
          "add a message as it stands");
    const gls_warning *w = gls_warning_list_get(l, 0);
    CHECK(w && w->code == GLS_WARNING_FEW_SEGMENTED &&
              strcmp(w->message, "a gap was segmented in only 3 of 40 frames") == 0 &&
              isnan(w->t0_s),
          "the first, formatted by the table: '%s'", w ? w->message : "(none)");
    w = gls_warning_list_get(l, 1);
    CHECK(w && w->t0_s == 0.25 && w->t1_s == 0.5 &&
              w->severity == GLS_WARNING_SEVERITY_WARNING,
          "the second keeps its span");
    CHECK(gls_warning_list_get(l, 3) == NULL, "none past the end");
    CHECK(gls_warning_list_add(l, GLS_WARNING_COUNT, NAN, NAN) == GLS_EINVAL &&
              gls_warning_list_add(NULL, GLS_WARNING_TEST, NAN, NAN, "x", 0.0, 1.0) ==
                  GLS_EINVAL &&
              gls_warning_list_add_message(l, GLS_WARNING_TEST, NAN, NAN, NULL) ==
                  GLS_EINVAL &&
              gls_warning_list_count(l) == 3,
          "bad arguments refused, the list as it was");

    char *text = gls_warning_list_json(l, 1);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    const cJSON *e = j ? cJSON_GetArrayItem(j, 0) : NULL;
    CHECK(j && cJSON_GetArraySize(j) == 2, "JSON from the second on: 2 entries");
    CHECK(e && strcmp(cJSON_GetObjectItem(e, "code")->valuestring, "test") == 0 &&
              strcmp(cJSON_GetObjectItem(e, "severity")->valuestring, "warning") == 0 &&
              cJSON_GetObjectItem(e, "t1_s")->valuedouble == 0.5,
          "its code, severity and span");
    e = j ? cJSON_GetArrayItem(j, 1) : NULL;
    CHECK(e && cJSON_IsNull(cJSON_GetObjectItem(e, "t0_s")) &&
              strcmp(cJSON_GetObjectItem(e, "message")->valuestring, "as said") == 0,
          "no span: null times");
    cJSON_Delete(j);
    gls_warning_json_free(text);

    gls_warning_list_truncate(l, 1);
    CHECK(gls_warning_list_count(l) == 1 && gls_warning_list_get(l, 1) == NULL,
          "truncated to one");
    text = gls_warning_list_json(NULL, 0);
    CHECK(text && strcmp(text, "[]") == 0, "no list: an empty array");
    gls_warning_json_free(text);
    gls_warning_list_free(l);
    gls_warning_list_free(NULL);
}

int main(void)
{
    test_table();
    test_list();
    return tu_finish();
}
