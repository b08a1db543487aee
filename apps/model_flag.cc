#include "apps/model_flag.h"

DEFINE_string(model, "",
              "import-aris: the ARIS model (1200, 1800, 3000); empty = from "
              "the PingMode's beam count, checked against the recording. "
              "infer: the network file written by fls3d distill.");
