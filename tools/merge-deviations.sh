#!/usr/bin/env bash
# Assemble docs/deviations.md from the per-topic fragments in docs/deviations.d/.
set -euo pipefail
cd "$(dirname "$0")/.."
{
  echo "# Deviations from the dissertation's text"
  echo
  echo "Where the dissertation is ambiguous or inconsistent, cloudsig takes the correct geometric"
  echo "(or tool-faithful) reading; each entry names the section, what the text says, what cloudsig"
  echo "does and why. Assembled from \`docs/deviations.d/*.md\` by \`tools/merge-deviations.sh\`."
  for part in workflow generator scan features fitting learning figures; do
    file="docs/deviations.d/$part.md"
    [ -f "$file" ] || continue
    echo
    # Demote every heading one level so each fragment becomes a section of this page.
    sed -e 's/^#/##/' "$file"
  done
} > docs/deviations.md
echo "docs/deviations.md: $(grep -c '' docs/deviations.md) lines"
