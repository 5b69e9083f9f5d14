# SPDX-License-Identifier: Apache-2.0
# The 500-pile experiment as a Kubernetes Indexed Job: 8 shards, one pod each. Every pod writes
# its share to /results/shard-K on a shared volume; a failed pod restarts and resumes (finished
# piles are kept). When all 8 complete, merge (docs/scale-out.md):
#   adom experiment merge /results/shard-* --out /results/merged
apiVersion: batch/v1
kind: Job
metadata:
  name: adom-experiment
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: shard
          image: adom:latest
          command: ["sh", "-c"]
          args:
            - exec adom experiment --piles 500 --seed 2013 --shard "${JOB_COMPLETION_INDEX}/8"
              --threads 2 --out "/results/shard-${JOB_COMPLETION_INDEX}"
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: adom-results  # ReadWriteMany, a few hundred MB
