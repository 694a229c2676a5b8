// The store's names as the index uses them: the index holds what the store
// persists, under the store's ids, and hands back its records.
#pragma once

#include "topomatch/storage/store.hpp"

namespace topomatch::index {

using storage::Change;
using storage::CollectionOptions;
using storage::DescriptorInfo;
using storage::IndexRow;
using storage::LabelCount;
using storage::ModelId;
using storage::ModelPage;
using storage::ModelQuery;
using storage::ModelRecord;
using storage::ModelSummary;
using storage::NewModel;
using storage::PutResult;
using storage::Store;
using storage::StoreOptions;

}  // namespace topomatch::index
