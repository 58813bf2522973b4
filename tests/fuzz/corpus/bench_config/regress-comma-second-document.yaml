name: x
---
,
