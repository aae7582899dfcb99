/* The names of the pipeline's kinds of input (pipeline.h): the
 * library's, shared by the pipeline, the batch's shards and summary. */
#include "pipeline.h"

const char *pipeline_kind_name(pipeline_kind k)
{
    return gls_pipeline_kind_name(k);
}
