# Kubernetes Indexed Job: one shard of a hoist load sweep per completion
# index, written to a shared volume; merge afterwards with
#   hoist merge studies/p16-reproduction.toml /shards --out /reports/p16-reproduction
apiVersion: batch/v1
kind: Job
metadata:
  name: hoist-sweep
spec:
  completions: 16
  parallelism: 16
  completionMode: Indexed
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: hoist
          image: hoist:latest          # an image with the hoist binary and the studies
          command: ["sh", "-c"]
          args:
            - hoist -q sweep studies/p16-reproduction.toml
              --shard "$JOB_COMPLETION_INDEX" --of 16 --threads 2 --out /shards
          resources:
            requests: { cpu: "2" }
          volumeMounts:
            - { name: shards, mountPath: /shards }
      volumes:
        - name: shards
          persistentVolumeClaim: { claimName: hoist-shards }
