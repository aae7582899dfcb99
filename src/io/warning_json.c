/* A list of warnings as JSON (see glissando/warning.h): the one
 * serialisation that the summaries and the Python package read. */
#include "glissando/warning.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>

/* Appends w to array as {"code", "severity", "message", "t0_s", "t1_s"}.
 * Returns 1, or 0 when out of memory. */
static int add(cJSON *array, const gls_warning *w)
{
    cJSON *e = cJSON_CreateObject();
    if (!e || !cJSON_AddItemToArray(array, e)) {
        cJSON_Delete(e);
        return 0;
    }
    const double t[2] = {w->t0_s, w->t1_s};
    static const char *const key[2] = {"t0_s", "t1_s"};
    int ok = cJSON_AddStringToObject(e, "code", gls_warning_name(w->code)) &&
             cJSON_AddStringToObject(e, "severity",
                                     gls_warning_severity_name(w->severity)) &&
             cJSON_AddStringToObject(e, "message", w->message);
    for (int k = 0; ok && k < 2; k++)
        ok = isfinite(t[k]) ? cJSON_AddNumberToObject(e, key[k], t[k]) != NULL
                            : cJSON_AddNullToObject(e, key[k]) != NULL;
    return ok;
}

char *gls_warning_list_json(const gls_warning_list *l, size_t from)
{
    cJSON *all = cJSON_CreateArray();
    int ok = all != NULL;
    for (size_t i = from; ok && i < gls_warning_list_count(l); i++)
        ok = add(all, gls_warning_list_get(l, i));
    char *text = ok ? cJSON_PrintUnformatted(all) : NULL;
    cJSON_Delete(all);
    return text;
}

void gls_warning_json_free(char *text)
{
    /* cJSON's allocator is the default, malloc. */
    free(text);
}
