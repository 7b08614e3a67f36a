/* A known-good source for the conformance tests (../broken/source_base.h without a defect): it
 * exercises the source paths of the checks (process without inputs, END_OF_STREAM). */
#include "../broken/source_base.h"
