# The folder every shard writes its report to and the merge reads them from. Pods on several
# nodes write to it at once: ReadWriteMany (NFS, CephFS, a cloud file store). On a one-node
# cluster ReadWriteOnce does as well.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: drm1-montecarlo-reports
  labels:
    app.kubernetes.io/name: drm1-montecarlo
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
