/* The similarity law over the built-in tables (the generated
 * similarity_table.c): the interpolator along a ray of rest openings. */
#include "glissando/similarity.h"
#include "model/similarity_impl.h"

gls_status gls_similarity_alloc_rest2(gls_similarity **out, int observable,
                                      double a01_m2, double a02_m2)
{
    *out = NULL;
    const gls_similarity_rest_table *rt = gls_similarity_rest_builtin_obs(observable);
    const gls_similarity_table *pt = gls_similarity_builtin_obs(observable);
    if (!rt || !pt)
        return GLS_EINVAL;
    const gls_similarity_rest2_table *r2 =
        observable == GLS_OBSERVABLE_GAP ? gls_similarity_rest2_builtin() : NULL;
    return gls__similarity_alloc_ray(out, rt, pt, gls_model_params_standard().a01_m2,
                                     r2, a01_m2, a02_m2);
}
