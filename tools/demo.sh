#!/usr/bin/env bash
# The main job. Until the service-robot demo lands this is a smoke run of what exists: the ROSPlan
# message packages are built and carry ROSPlan's md5 sums.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck disable=SC1091
source "$root/env.sh"
for type in rosplan_dispatch_msgs/ActionDispatch rosplan_dispatch_msgs/ActionFeedback \
            rosplan_knowledge_msgs/KnowledgeItem; do
  printf '%-40s %s\n' "$type" "$(rosmsg md5 "$type")"
done
python -m pytest -q -p no:cacheprovider "$root/test/unit/test_message_md5.py"
