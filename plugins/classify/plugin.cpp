// The saccade_classify plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (adaboost.cpp, svm.cpp, pca.cpp, reject.cpp).
#include <saccade/plugin.hpp>

namespace saccade::classify {
const NodeClass& adaboost_node();
const NodeClass& svm_node_class();
const NodeClass& pca_node();
const NodeClass& reject_node();
}  // namespace saccade::classify

SACCADE_PLUGIN_NODES("saccade-classify", "0.1.0", saccade::classify::adaboost_node,
                     saccade::classify::svm_node_class, saccade::classify::pca_node,
                     saccade::classify::reject_node)
