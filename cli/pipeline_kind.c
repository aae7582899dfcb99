/* The names of the pipeline's kinds of input (pipeline.h), shared by the
 * pipeline, the report's pages and the batch summary. */
#include "pipeline.h"

const char *pipeline_kind_name(pipeline_kind k)
{
    return k == PIPELINE_TRAJECTORY ? "trajectory"
           : k == PIPELINE_CONTOURS ? "contours"
                                    : "video";
}
