#!/bin/sh
# Above the kernel and the engine, everything but the attitude model itself is generic
# (#15): no file of include/ or src/ outside the model directories names an Andoyer
# variable or a symbol of the attitude model. Usage: generic_names.sh SOURCE_DIR
cd "${1:?usage: generic_names.sh SOURCE_DIR}" || exit 2
words='ell|mu|nu|cI|sI|cJ|sJ|kappa|a1|a3|n_mu|n_nu|n_ell|rate_ell|rate_mu|rate_nu|Andoyer|AndoyerState|andoyer'
hits=$(grep -rnwE "$words" include src --include='*.hpp' --include='*.cpp' | grep -vE '^(include/deprit/model|src/model)/')
quoted=$(grep -rnE '"(L|M|N)"' include src --include='*.hpp' --include='*.cpp' | grep -vE '^(include/deprit/model|src/model)/')
if [ -n "$hits$quoted" ]; then
  echo "attitude names outside the model directories:"
  printf '%s\n' "$hits" "$quoted" | grep -v '^$'
  exit 1
fi
echo "no attitude names outside include/deprit/model and src/model"
