// SPDX-License-Identifier: Apache-2.0
// Validates Kubernetes manifests against the Kubernetes API's OpenAPI schema (kubernetes-models'
// generated validators): every document of every file given, by its apiVersion and kind.
//   node scripts/k8s-validate/validate.mjs docker/k8s-experiment-job.yaml ...
// Exit 0 when all are valid, 1 with each error on stderr otherwise.
import { readFileSync } from "node:fs";
import { parseAllDocuments } from "yaml";

// apiVersion "batch/v1" -> module "kubernetes-models/batch/v1"; "v1" -> "kubernetes-models/v1".
async function modelOf(apiVersion, kind) {
  const module = await import(`kubernetes-models/${apiVersion}`).catch(() => null);
  return module && module[kind];
}

let failures = 0;
for (const file of process.argv.slice(2)) {
  const docs = parseAllDocuments(readFileSync(file, "utf8"));
  for (const [i, doc] of docs.entries()) {
    const where = `${file}, document ${i + 1}`;
    if (doc.errors.length) {
      console.error(`${where}: not YAML: ${doc.errors[0].message}`);
      failures++;
      continue;
    }
    const object = doc.toJS();
    const Model = object && (await modelOf(object.apiVersion, object.kind));
    if (!Model) {
      console.error(`${where}: no Kubernetes kind ${object?.apiVersion}/${object?.kind}`);
      failures++;
      continue;
    }
    try {
      new Model(object).validate();
      console.log(`${where}: a valid ${object.apiVersion} ${object.kind}`);
    } catch (e) {
      console.error(`${where}: ${e.message}`);
      failures++;
    }
  }
}
process.exit(failures ? 1 : 0);
